// The page of `phasespace serve`: builds the controls from the scene the server reports, sends
// each change with a render request and shows the PNG it returns. One request at a time per
// page: changes made while one is in flight are merged, so only the newest value of a dragged
// slider is rendered. The time scrubber asks for one animation frame the same way; play opens
// a Server-Sent Events stream of frames. window.phasespace exposes what the browser test reads.
// (A module: its names stay out of window's, which has a status and an open of its own.)

const $ = (id) => document.getElementById(id);
const state = {
  client: 0, name: '', seq: 0, shownSeq: 0, inFlight: false,
  pending: null,       // {text?, set: {KEY: VALUE}} not yet sent
  pendingSince: 0,     // performance.now() of the newest change in pending
  edits: 0,            // edits typed into the editor: a reply asked for before one is stale
  schemes: [], themes: [], controls: null, objectUrl: '',
  pendingFrame: null,  // the scrubber's frame not yet asked for
  play: null,          // the EventSource while playing
  ffmpeg: false, forces: [], text: '',
};
window.phasespace = { latencies: [], timings: [], shownSeq: 0, error: '', renders: 0, idle: false,
                      frame: -1, frames: [], playing: false, played: null };

async function api(path, body) {
  const init = body === undefined ? {} :
    { method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify(body) };
  const res = await fetch(path, init);
  return res;
}

function status(text) { $('status').textContent = text; }

function showError(message, line, column) {
  window.phasespace.error = message;
  const box = $('error');
  box.hidden = !message;
  box.textContent = message ? (line ? `line ${line}, column ${column}: ` : '') + message : '';
  markError(line || 0, column || 0);
}

// The editor's error mark: the line shaded, a bar before the column (a layer under the text).
function markError(line, column) {
  const marks = $('marks');
  marks.textContent = '';
  marks.dataset.line = line;
  const lines = $('text').value.split('\n');
  lines.forEach((text, i) => {
    const row = document.createElement('span');
    if (i + 1 === line) {
      row.className = 'err-line';
      const at = Math.max(0, Math.min(text.length, column - 1));
      row.append(text.slice(0, at));
      const col = document.createElement('span');
      col.className = 'err-col';
      col.textContent = text.slice(at) || ' ';
      row.append(col);
    } else {
      row.textContent = text;
    }
    marks.append(row, i + 1 < lines.length ? '\n' : '');
  });
  marks.scrollTop = $('text').scrollTop;
}

function figureSize() {
  const choice = $('size').value;
  if (choice !== 'fit') {
    const [w, h] = choice.split('x').map(Number);
    return { width: w, height: h };
  }
  const box = $('figure');
  const c = state.controls;
  const paneHeight = box.clientHeight - $('scrubber').offsetHeight;
  if (c && c.width > 0 && c.height > 0) {
    // the scene's own layout (its width and height in logical px) scaled to the pane, so that
    // titles and labels keep the room the scene gives them
    const f = Math.min(box.clientWidth / c.width, paneHeight / c.height);
    const scale = Math.max(0.25, Math.floor(f * 1000) / 1000);  // figure.scale >= 0.25
    return { width: c.width, height: c.height, scale,
             cssWidth: Math.round(c.width * scale), cssHeight: Math.round(c.height * scale) };
  }
  return { width: Math.max(160, Math.floor(box.clientWidth)),
           height: Math.max(120, Math.floor(paneHeight)) };
}

// Queues a change ({text} or {set: {KEY: VALUE}}) and renders the newest state.
function change(delta) {
  if (state.play) stopPlay();
  state.pendingFrame = null;
  const p = state.pending || { set: {} };
  if (delta.text !== undefined) { p.text = delta.text; p.set = {}; }
  Object.assign(p.set, delta.set || {});
  state.pending = p;
  state.pendingSince = performance.now();
  pump();
}

// Shows the PNG `blob` (at the CSS size `size`, when given); resolves once it is decoded.
async function show(blob, size) {
  const url = URL.createObjectURL(blob);
  const img = $('image');
  img.src = url;
  await img.decode();
  if (size) {
    img.style.width = (size.cssWidth || size.width) + 'px';
    img.style.height = (size.cssHeight || size.height) + 'px';
  }
  if (state.objectUrl) URL.revokeObjectURL(state.objectUrl);
  state.objectUrl = url;
}

// The scrubber at frame k, time t [s].
function scrubTo(k, t) {
  $('scrub').value = k;
  $('scrub-time').textContent = `${fmt(t)} s`;
  window.phasespace.frame = k;
}

async function pumpFrame() {
  const k = state.pendingFrame;
  state.pendingFrame = null;
  state.inFlight = true;
  const seq = ++state.seq;
  try {
    const res = await fetch(`/api/frame?client=${state.client}&seq=${seq}&frame=${k}`);
    if (res.ok) {
      await show(await res.blob());
      scrubTo(k, Number(res.headers.get('X-Phasespace-Time')));
      window.phasespace.shownSeq = seq;
      showError('');
    } else {
      const j = await res.json().catch(() => ({ error: `HTTP ${res.status}` }));
      if (!j.stale) showError(j.error || `HTTP ${res.status}`);
    }
  } catch (e) {
    showError(String(e));
  } finally {
    state.inFlight = false;
  }
  pump();
}

async function pump() {
  window.phasespace.idle = !state.inFlight && !state.pending && state.pendingFrame === null &&
                           state.client !== 0;
  if (state.inFlight || !state.client) return;
  if (!state.pending) {
    if (state.pendingFrame !== null) pumpFrame();
    return;
  }
  window.phasespace.idle = false;
  const p = state.pending;
  const since = state.pendingSince;
  state.pending = null;
  state.inFlight = true;
  const seq = ++state.seq;
  const size = figureSize();
  const body = { client: state.client, seq, width: size.width, height: size.height,
                 scale: (size.scale || 1) * (window.devicePixelRatio || 1) };
  if (p.text !== undefined) body.text = p.text;
  if (Object.keys(p.set).length) body.set = p.set;
  try {
    const res = await api('/api/render', body);
    if (res.ok) {
      await show(await res.blob(), size);
      const img = $('image');
      const ms = performance.now() - since;
      state.shownSeq = seq;
      window.phasespace.shownSeq = seq;
      window.phasespace.renders++;
      window.phasespace.latencies.push(ms);
      const timing = Object.fromEntries((res.headers.get('Server-Timing') || '').split(',')
        .map((e) => /(\w+);dur=([\d.]+)/.exec(e)).filter(Boolean).map((m) => [m[1], Number(m[2])]));
      window.phasespace.timings.push(timing);
      status(`${img.naturalWidth}×${img.naturalHeight} in ${ms.toFixed(0)} ms` +
             (timing.render !== undefined ? ` (render ${timing.render.toFixed(0)}, PNG ${timing.encode.toFixed(0)} ms)` : ''));
      showError('');
      if (p.text !== undefined || p.set['model.force'] !== undefined) await refreshControls();
      else if (Object.keys(p.set).length) refreshText();
      resetScrubber();
    } else {
      const j = await res.json().catch(() => ({ error: `HTTP ${res.status}` }));
      if (!j.stale) {
        showError(j.error || `HTTP ${res.status}`, j.line, j.column);
        if (p.set && Object.keys(p.set).length) await refreshControls();
      }
    }
  } catch (e) {
    showError(String(e));
  } finally {
    state.inFlight = false;
  }
  pump();
}

// The scrubber over the animation's frames of the figure on screen, at its end (the still).
function resetScrubber() {
  const a = state.controls && state.controls.animation;
  if (!a) return;
  $('scrub').max = Math.max(0, a.frames - 1);
  scrubTo(Math.max(0, a.frames - 1), Math.min(a.run_end, (a.frames - 1) * a.time_scale / a.fps));
  window.phasespace.frame = -1;  // the still, not a frame
}

// Play: the server pushes the animation's frames (Server-Sent Events) from the scrubber's
// frame (from 0 at its end) at the animation's fps, skipping frames it cannot render in time.
function startPlay() {
  if (!state.client || state.play) return;
  const a = state.controls.animation;
  const at = Number($('scrub').value);
  const from = at >= a.frames - 1 ? 0 : at;
  const es = new EventSource(`/api/play?client=${state.client}&from=${from}`);
  state.play = es;
  window.phasespace.playing = true;
  window.phasespace.frames = [];
  window.phasespace.played = null;
  $('play').textContent = '❚❚ pause';
  let showing = Promise.resolve();
  es.addEventListener('frame', (ev) => {
    const f = JSON.parse(ev.data);
    const bytes = Uint8Array.from(atob(f.png), (ch) => ch.charCodeAt(0));
    window.phasespace.frames.push({ frame: f.frame, dropped: f.dropped, bytes: bytes.length });
    showing = showing.then(async () => {
      if (state.play !== es) return;
      await show(new Blob([bytes], { type: 'image/png' }));
      scrubTo(f.frame, f.t);
      status(`frame ${f.frame + 1} / ${f.frames}` + (f.dropped ? ` (${f.dropped} dropped)` : ''));
    });
  });
  let ended = false;
  es.addEventListener('end', (ev) => {
    const end = JSON.parse(ev.data);
    ended = true;
    es.close();  // no reconnection
    showing.then(() => {
      window.phasespace.played = end;
      if (state.play === es) stopPlay();
    });
  });
  es.addEventListener('failure', (ev) => {
    showError(JSON.parse(ev.data).error);
    stopPlay();
  });
  // a lost connection: no reconnection (it would start the animation again)
  es.onerror = () => { if (state.play === es && !ended) stopPlay(); };
}

function stopPlay() {
  if (state.play) state.play.close();
  state.play = null;
  window.phasespace.playing = false;
  $('play').textContent = '▶ play';
}

function fmt(x) {
  if (x === 0) return '0';
  const a = Math.abs(x);
  return a >= 1e4 || a < 1e-3 ? x.toExponential(2) : String(Number(x.toPrecision(3)));
}

// A slider row; `log` maps the slider's 0..1000 onto [lo, hi] logarithmically.
function slider(key, label, value, lo, hi, log) {
  const row = document.createElement('label');
  row.className = 'control';
  const input = document.createElement('input');
  input.type = 'range';
  input.min = 0; input.max = 1000; input.step = 1;
  input.id = 'control-' + key;
  input.dataset.key = key;
  const out = document.createElement('output');
  const toValue = (s) => log ? lo * Math.pow(hi / lo, s / 1000) : lo + (hi - lo) * s / 1000;
  const toSlider = (v) => log ? 1000 * Math.log(v / lo) / Math.log(hi / lo) : 1000 * (v - lo) / (hi - lo);
  input.value = Math.round(toSlider(value));
  out.textContent = fmt(value);
  input.addEventListener('input', () => {
    const v = Number(toValue(Number(input.value)).toPrecision(4));
    out.textContent = fmt(v);
    change({ set: { [key]: v } });
  });
  row.append(label, input, out);
  return row;
}

function around(x, fallback) {
  const a = Math.abs(x) || fallback;
  return [-2 * a, 2 * a];
}

function buildControls(c) {
  state.controls = c;
  const box = $('controls');
  box.textContent = '';
  const dt = c.dt;
  box.append(slider('sim.dt', 'Δt [s]', dt, dt / 30, dt * 30, true));
  box.append(slider('model.m', 'm [kg]', c.m, c.m / 10, c.m * 10, true));
  box.append(slider('model.k', 'k [N/m]', c.k, c.k / 10, c.k * 10, true));
  box.append(slider('model.c', 'c [N s/m]', c.c, 0, Math.max(1, 4 * c.c), false));
  const [q0, q1] = around(c.q0, 1);
  box.append(slider('initial.q0', 'q0 [m]', c.q0, q0, q1, false));
  const [v0, v1] = around(c.v0, 1);
  box.append(slider('initial.v0', 'v0 [m/s]', c.v0, v0, v1, false));
  box.append(slider('sim.duration', 'duration [s]', c.duration, c.duration / 20, c.duration * 4, true));
  const forceRow = document.createElement('label');
  forceRow.className = 'control';
  const force = document.createElement('select');
  force.id = 'control-model.force';
  const forces = state.forces.includes(c.force) ? state.forces : [...state.forces, c.force];
  for (const f of forces) {
    force.append(new Option(f.length > 24 ? f.slice(0, 24) + '…' : f, f, false, f === c.force));
  }
  // another law: its parameters start at their defaults (the old law's go)
  force.addEventListener('change',
    () => change({ set: { 'model.force': force.value, 'model.params': {} } }));
  forceRow.append('force', force, document.createElement('span'));
  box.append(forceRow);
  for (const p of c.params) {
    const v = p.value;
    const a = Math.max(Math.abs(v), Math.abs(p.default)) || 1;
    const lo = Math.min(v, p.default) < 0 ? -4 * a : 0;
    box.append(slider('model.params.' + p.name, p.name, v, lo, 4 * a, false));
  }
  const schemes = document.createElement('div');
  schemes.className = 'schemes';
  for (const name of state.schemes) {
    const l = document.createElement('label');
    const box2 = document.createElement('input');
    box2.type = 'checkbox';
    box2.value = name;
    box2.checked = c.schemes.includes(name);
    box2.addEventListener('change', () => {
      const on = [...schemes.querySelectorAll('input:checked')].map((e) => e.value);
      if (on.length) change({ set: { 'sim.schemes': on } });
    });
    l.append(box2, ' ' + name);
    schemes.append(l);
  }
  box.append(schemes);
  const extra = document.createElement('div');
  extra.className = 'control';
  if (c.initial !== 'single') {
    const n = document.createElement('input');
    n.type = 'number'; n.min = 1; n.value = c.n; n.id = 'control-initial.n';
    n.addEventListener('change', () => change({ set: { 'initial.n': Number(n.value) } }));
    extra.append('springs', n, document.createElement('span'));
  }
  box.append(extra);
  const themeRow = document.createElement('label');
  themeRow.className = 'control';
  const theme = document.createElement('select');
  for (const t of state.themes) theme.append(new Option(t, t, false, t === c.theme));
  theme.addEventListener('change', () => change({ set: { 'figure.theme': theme.value } }));
  themeRow.append('theme', theme, document.createElement('span'));
  box.append(themeRow);
}

async function refreshControls() {
  const edits = state.edits;
  const res = await api(`/api/controls?client=${state.client}`);
  if (!res.ok) return;
  const j = await res.json();
  buildControls(j.controls);
  showSets(j.sets, edits);
}

// The editor shows the keys the controls set, written into the scene's text.
async function refreshText() {
  const edits = state.edits;
  const res = await api(`/api/controls?client=${state.client}`);
  if (res.ok) showSets((await res.json()).sets, edits);
}

// Writes `sets` into the editor, unless the user has typed since `edits` (the count when the
// reply was asked for): a slow reply never replaces what was typed after it was asked.
function showSets(sets, edits) {
  if (document.activeElement === $('text')) return;  // not while typing
  if (edits !== state.edits) return;
  $('text').value = withSets(state.text, sets);
  markError(0, 0);
}

// `text` (TOML) with each KEY = VALUE of `sets` ({"model.params.beta": "2"}, TOML values)
// written in: the key replaced in its table, else added at the table's end (the table added
// when absent); model.params.NAME goes into the inline params table when there is one.
function withSets(text, sets) {
  const lines = text.split('\n');
  const esc = (x) => x.replace(/[.*+?^${}()|[\]\\]/g, '\\$&');
  for (const [dotted, value] of Object.entries(sets)) {
    const dot = dotted.indexOf('.');
    const table = dotted.slice(0, dot);
    const key = dotted.slice(dot + 1);
    const header = new RegExp(`^\\s*\\[\\s*${esc(table)}\\s*\\]\\s*(#.*)?$`);
    let start = lines.findIndex((l) => header.test(l));
    if (start < 0) { lines.push('', `[${table}]`); start = lines.length - 1; }
    let end = start + 1;
    while (end < lines.length && !/^\s*\[/.test(lines[end])) end++;
    const body = lines.slice(start + 1, end);
    if (key.startsWith('params.')) {
      const pi = body.findIndex((l) => /^\s*params\s*=\s*\{[^#]*\}\s*(#.*)?$/.test(l));
      if (pi >= 0) {
        const name = key.slice(7);
        const i = start + 1 + pi;
        const inner = lines[i].replace(/^\s*params\s*=\s*\{/, '').replace(/\}\s*(#.*)?$/, '');
        const items = inner.split(',').map((x) => x.trim())
          .filter((x) => x && !new RegExp(`^${esc(name)}\\s*=`).test(x));
        items.push(`${name} = ${value}`);
        lines[i] = `params = { ${items.join(', ')} }`;
        continue;
      }
    }
    const at = body.findIndex((l) => new RegExp(`^\\s*${esc(key)}\\s*=`).test(l));
    if (at >= 0) {
      lines[start + 1 + at] = `${key} = ${value}`;
    } else {
      let last = end;
      while (last > start + 1 && lines[last - 1].trim() === '') last--;
      lines.splice(last, 0, `${key} = ${value}`);
      end++;
    }
  }
  return lines.join('\n');
}

async function open(index) {
  const res = await api('/api/clients', { scene: index });
  const j = await res.json();
  if (!res.ok) { showError(j.error); return; }
  state.client = j.client;
  state.name = j.name;
  state.seq = 0;
  $('text').value = j.text;
  state.text = j.text;
  markError(0, 0);
  $('download-png').href = `/api/png?client=${j.client}`;
  $('download-png').download = j.name + '.png';
  $('download-scene').href = `/api/scene?client=${j.client}`;
  $('download-scene').download = j.name + '.toml';
  for (const [id, path] of [['pdf', 'vector'], ['svg', 'vector'], ['gif', 'animation'],
                            ['mp4', 'animation']]) {
    const a = $('download-' + id);
    a.href = `/api/${path}?client=${j.client}&format=${id}`;
    a.download = j.name + '.' + id;
  }
  if (!state.ffmpeg) {
    const a = $('download-mp4');
    a.removeAttribute('href');
    a.classList.add('off');
    a.textContent = 'MP4 (needs ffmpeg)';
    a.title = 'the server has no ffmpeg (Debian package ffmpeg)';
  }
  buildControls(j.controls);
  change({});
}

async function start() {
  // the token stays in the cookie; the address bar loses it
  if (location.search.includes('token=')) history.replaceState(null, '', '/');
  const res = await api('/api/scenes');
  const j = await res.json();
  if (!res.ok) { showError(j.error); return; }
  state.schemes = j.schemes;
  state.themes = j.themes;
  state.forces = j.forces;
  state.ffmpeg = j.ffmpeg;
  j.scenes.forEach((name, i) => $('scene').append(new Option(name, i)));
  $('scene').addEventListener('change', () => open(Number($('scene').value)));
  $('size').addEventListener('change', () => change({}));
  $('play').addEventListener('click', () => {
    if (state.play) { stopPlay(); return; }
    if (state.controls) startPlay();
  });
  $('scrub').addEventListener('input', () => {
    if (state.play) stopPlay();
    state.pendingFrame = Number($('scrub').value);
    pump();
  });
  let editTimer = 0;
  $('text').addEventListener('input', () => {
    state.edits++;
    markError(0, 0);
    clearTimeout(editTimer);
    editTimer = setTimeout(() => {
      state.text = $('text').value;
      change({ text: state.text });
    }, 250);
  });
  $('text').addEventListener('scroll', () => {
    $('marks').scrollTop = $('text').scrollTop;
    $('marks').scrollLeft = $('text').scrollLeft;
  });
  let resizeTimer = 0;
  window.addEventListener('resize', () => {
    clearTimeout(resizeTimer);
    resizeTimer = setTimeout(() => { if ($('size').value === 'fit') change({}); }, 150);
  });
  if (j.save) {
    $('save').hidden = false;
    $('save').addEventListener('click', async () => {
      const name = prompt('file name (letters, digits, _ and -)', state.name);
      if (!name) return;
      const r = await api('/api/save', { client: state.client, name });
      const k = await r.json();
      if (r.ok) status('saved ' + k.png); else showError(k.error);
    });
  }
  await open(0);
}

start();
