// The page of `phasespace serve`: builds the controls from the scene the server reports, sends
// each change with a render request and shows the PNG it returns. One request at a time per
// page: changes made while one is in flight are merged, so only the newest value of a dragged
// slider is rendered. window.phasespace exposes what the browser test reads.
// (A module: its names stay out of window's, which has a status and an open of its own.)

const $ = (id) => document.getElementById(id);
const state = {
  client: 0, name: '', seq: 0, shownSeq: 0, inFlight: false,
  pending: null,       // {text?, set: {KEY: VALUE}} not yet sent
  pendingSince: 0,     // performance.now() of the newest change in pending
  schemes: [], themes: [], controls: null, objectUrl: '',
  play: null,          // {t, end} while playing
};
window.phasespace = { latencies: [], timings: [], shownSeq: 0, error: '', renders: 0, idle: false };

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
  if (c && c.width > 0 && c.height > 0) {
    // the scene's own layout (its width and height in logical px) scaled to the pane, so that
    // titles and labels keep the room the scene gives them
    const f = Math.min(box.clientWidth / c.width, box.clientHeight / c.height);
    const scale = Math.max(0.25, Math.floor(f * 1000) / 1000);  // figure.scale >= 0.25
    return { width: c.width, height: c.height, scale,
             cssWidth: Math.round(c.width * scale), cssHeight: Math.round(c.height * scale) };
  }
  return { width: Math.max(160, Math.floor(box.clientWidth)),
           height: Math.max(120, Math.floor(box.clientHeight)) };
}

// Queues a change ({text} or {set: {KEY: VALUE}}) and renders the newest state.
function change(delta) {
  const p = state.pending || { set: {} };
  if (delta.text !== undefined) { p.text = delta.text; p.set = {}; }
  Object.assign(p.set, delta.set || {});
  state.pending = p;
  state.pendingSince = performance.now();
  pump();
}

async function pump() {
  window.phasespace.idle = !state.inFlight && !state.pending && state.client !== 0;
  if (state.inFlight || !state.pending || !state.client) return;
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
      const blob = await res.blob();
      const url = URL.createObjectURL(blob);
      const img = $('image');
      img.src = url;
      await img.decode();
      img.style.width = (size.cssWidth || size.width) + 'px';
      img.style.height = (size.cssHeight || size.height) + 'px';
      if (state.objectUrl) URL.revokeObjectURL(state.objectUrl);
      state.objectUrl = url;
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
      if (p.text !== undefined) await refreshControls();
      if (state.play) setTimeout(playStep, 0);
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

// Play: the run grows from 0 to the duration it had, one render after the other (each frame
// is requested when the previous one is on screen, so the rate is what the server renders).
function playStep() {
  const p = state.play;
  if (!p) return;
  p.t = Math.min(p.end, p.t + p.end / 90);
  if (p.t >= p.end) stopPlay();
  change({ set: { 'sim.duration': Number(p.t.toPrecision(6)) } });
}

function stopPlay() {
  state.play = null;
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
  const res = await api(`/api/controls?client=${state.client}`);
  if (res.ok) buildControls((await res.json()).controls);
}

async function open(index) {
  const res = await api('/api/clients', { scene: index });
  const j = await res.json();
  if (!res.ok) { showError(j.error); return; }
  state.client = j.client;
  state.name = j.name;
  state.seq = 0;
  $('text').value = j.text;
  markError(0, 0);
  $('download-png').href = `/api/png?client=${j.client}`;
  $('download-png').download = j.name + '.png';
  $('download-scene').href = `/api/scene?client=${j.client}`;
  $('download-scene').download = j.name + '.toml';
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
  j.scenes.forEach((name, i) => $('scene').append(new Option(name, i)));
  $('scene').addEventListener('change', () => open(Number($('scene').value)));
  $('size').addEventListener('change', () => change({}));
  $('play').addEventListener('click', () => {
    if (state.play) { stopPlay(); return; }
    if (!state.controls) return;
    state.play = { t: 0, end: state.controls.duration };
    $('play').textContent = '❚❚ pause';
    playStep();
  });
  let editTimer = 0;
  $('text').addEventListener('input', () => {
    markError(0, 0);
    clearTimeout(editTimer);
    editTimer = setTimeout(() => change({ text: $('text').value }), 250);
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
