// How `phasespace serve` pushes an animation (Server-Sent Events): one client plays SCENE from
// frame 0 to its end; prints the frames delivered against the animation's, the frames the
// producer skipped to keep the fps and those dropped for the reader, and the time taken against
// the animation's own duration (frames / fps).
//   node tests/benchmarks/serve_play.mjs build/release/bin/phasespace [SCENE]
import { startServe } from '../server/serve_process.mjs';

const [exe, scene = 'assets/scenes/euler-spirals-animation.toml'] = process.argv.slice(2);
const { server, base, headers } = await startServe(exe, scene);
const id = (await (await fetch(base + '/api/clients', { method: 'POST', headers, body: '{}' })).json()).client;
// the figure on screen first, as the page shows it before play
const shown = await fetch(base + '/api/render', { method: 'POST', headers,
  body: JSON.stringify({ client: id, seq: 1, width: 960, height: 540, scale: 1 }) });
await shown.arrayBuffer();
if (shown.status !== 200) console.error(`render: HTTP ${shown.status}`);
const t0 = performance.now();
const res = await fetch(`${base}/api/play?client=${id}&from=0`, { headers });
if (res.status !== 200) console.error(`play: HTTP ${res.status} ${await res.text()}`);
let text = '', delivered = 0, last = null, first = null;
const decoder = new TextDecoder();
for await (const chunk of res.body) {
  text += decoder.decode(chunk, { stream: true });
  let at;
  while ((at = text.indexOf('\n\n')) >= 0) {
    const event = text.slice(0, at); text = text.slice(at + 2);
    const name = /^event: (.*)$/m.exec(event)?.[1];
    const data = /^data: (.*)$/m.exec(event)?.[1];
    if (name === 'frame') {
      const f = JSON.parse(data); delivered++; last = f;
      if (first === null) first = performance.now() - t0;
    }
    if (name === 'end' || name === 'failure') { if (name === 'failure') console.error(data); text = ''; break; }
  }
  if (last && last.frame + 1 >= last.frames) break;
}
const elapsed = (performance.now() - t0) / 1000;
const controls = await (await fetch(`${base}/api/controls?client=${id}`, { headers })).json();
const fps = controls.controls?.animation?.fps;
console.log(`${scene}: ${delivered} of ${last?.frames} frames pushed, ${last?.skipped ?? 0} skipped ` +
            `to keep ${fps} fps, ${last?.dropped ?? 0} dropped for the reader; first frame after ` +
            `${first?.toFixed(0)} ms; ${elapsed.toFixed(2)} s against the animation's ` +
            `${fps ? (last?.frames / fps).toFixed(2) : '?'} s`);
server.kill('SIGTERM');
await new Promise((resolve) => server.on('exit', resolve));
