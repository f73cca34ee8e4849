// Load test of `phasespace serve` on loopback (ctest: ServeUnderLoad): N clients (default 20)
// each changing sliders for S seconds (default 30), one request at a time each, as the page does.
//   node tests/server/serve_load.mjs build/release/bin/phasespace [CLIENTS] [SECONDS] [SCENE]
// Prints requests, failures (anything but 200 and a 409 stale), p50/p95/p99 latency and the
// server's RSS after a warm-up (the first 20 % of the time) and at the end. Fails (exit 1) on a
// failed request, a server that does not end with 0 on SIGTERM, or an RSS at the end more than
// 20 % above the RSS after warm-up. The latency is printed, never checked.
import { startServe } from './serve_process.mjs';
import fs from 'node:fs';

const [exe, clientsArg = '20', secondsArg = '30', scene = 'assets/scenes/five-schemes.toml'] =
  process.argv.slice(2);
const clients = Number(clientsArg), seconds = Number(secondsArg);
const { server, base, headers } = await startServe(exe, scene);
const rss = () => Number(/VmRSS:\s+(\d+)/.exec(fs.readFileSync(`/proc/${server.pid}/status`, 'utf8'))[1]) / 1024;

const latencies = [];
let failures = 0, stale = 0, requests = 0;
const start = performance.now();
const end = start + seconds * 1000;
let warm = 0;
setTimeout(() => { warm = rss(); }, seconds * 200);
async function client(i) {
  const r = await fetch(base + '/api/clients', { method: 'POST', headers, body: '{}' });
  const id = (await r.json()).client;
  let seq = 0;
  while (performance.now() < end) {
    const dt = 0.002 * Math.pow(50, Math.random());
    const body = { client: id, seq: ++seq, width: 640, height: 360, scale: 1, set: { 'sim.dt': dt } };
    const t0 = performance.now();
    const res = await fetch(base + '/api/render', { method: 'POST', headers, body: JSON.stringify(body) });
    await res.arrayBuffer();
    requests++;
    if (res.status === 200) latencies.push(performance.now() - t0);
    else if (res.status === 409) stale++;
    else { failures++; console.error(`client ${i}: HTTP ${res.status}`); }
  }
}
await Promise.all(Array.from({ length: clients }, (_, i) => client(i)));
const last = rss();
latencies.sort((a, b) => a - b);
const q = (p) => latencies[Math.min(latencies.length - 1, Math.floor(p * latencies.length))].toFixed(0);
console.log(`${clients} clients x ${seconds} s on ${scene} at 640x360: ${requests} requests, ` +
            `${failures} failed, ${stale} stale; latency p50 ${q(0.5)} ms, p95 ${q(0.95)} ms, ` +
            `p99 ${q(0.99)} ms; RSS ${warm.toFixed(0)} MB after warm-up, ${last.toFixed(0)} MB at the end ` +
            `(${(100 * (last / warm - 1)).toFixed(1)} %)`);
server.kill('SIGTERM');
const code = await new Promise((resolve) => server.on('exit', (c) => resolve(c)));
console.log(`server exit code ${code}`);
const grew = last > 1.2 * warm;
if (grew) console.error(`RSS grew by more than 20 % after warm-up`);
process.exit(failures || code !== 0 || grew || requests === 0 ? 1 : 0);
