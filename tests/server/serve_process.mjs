// `phasespace serve` started for a script on loopback: the process, its base URL, its token and
// the headers a request needs (shared by serve_load.mjs and tests/benchmarks/serve_play.mjs).
import { spawn } from 'node:child_process';

export async function startServe(exe, scene) {
  const server = spawn(exe, ['serve', '--port', '0', scene], { stdio: ['ignore', 'pipe', 'inherit'] });
  const url = await new Promise((resolve) => {
    let out = '';
    server.stdout.on('data', (d) => { out += d; if (out.includes('\n')) resolve(out.split('\n')[0]); });
  });
  const base = url.slice(0, url.indexOf('/?token='));
  const token = url.slice(url.indexOf('token=') + 6);
  const headers = { 'Content-Type': 'application/json', 'X-Phasespace-Token': token };
  return { server, base, token, headers };
}
