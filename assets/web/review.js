// The review tool of a golden report (report.html, inlined; no network unless served by
// `phasespace golden review`, which adds approve buttons). Each failed case gets a viewer:
// 1 side by side, 2 swipe, 3 onion skin, 4 blink, 5 diff; zoom (wheel, +/-) and pan (drag)
// shared by the case's views; a jump to each cluster of differing pixels. Keys: j/k next and
// previous case, 1-5 modes, f failed only, a approve (when served). A frames case has a frame
// strip: clicking a frame whose images the report kept shows them in the case's views.
// window.phasespaceReview is the tool's state, for tests.
(() => {
  'use strict';
  const MODES = ['side', 'swipe', 'onion', 'blink', 'diff'];
  const KIND_LABELS = {
    'size-mismatch': 'size mismatch', ssim: 'SSIM below its minimum', 'delta-e': 'CIEDE2000',
    pixels: 'differing pixels', 'missing-baseline': 'missing baseline', 'no-image': 'no image',
  };
  const served = window.PHASESPACE_REVIEW || null;
  const cases = [];
  let current = -1;

  function el(tag, attrs, children) {
    const e = document.createElement(tag);
    for (const [k, v] of Object.entries(attrs || {})) {
      if (k === 'text') e.textContent = v; else e.setAttribute(k, v);
    }
    for (const c of children || []) e.appendChild(c);
    return e;
  }

  function loaded(img) {
    if (!img) return Promise.resolve(null);
    if (img.complete && img.naturalWidth) return Promise.resolve(img);
    return new Promise((resolve) => {
      img.addEventListener('load', () => resolve(img), { once: true });
      img.addEventListener('error', () => resolve(null), { once: true });
    });
  }

  // the canvases of the current mode, drawn with the case's shared zoom and offset
  function draw(c) {
    for (const [k, canvas] of c.canvases.entries()) {
      const ctx = canvas.getContext('2d');
      ctx.setTransform(1, 0, 0, 1, 0, 0);
      ctx.clearRect(0, 0, canvas.width, canvas.height);
      ctx.imageSmoothingEnabled = false;
      const z = c.zoom;
      const put = (img) => {
        if (!img) return;
        ctx.setTransform(z, 0, 0, z, -c.ox * z, -c.oy * z);
        ctx.drawImage(img, 0, 0);
        ctx.setTransform(1, 0, 0, 1, 0, 0);
      };
      const { expected, actual, diff } = c.images;
      if (c.mode === 'side') {
        put([expected, actual, diff][k]);
      } else if (c.mode === 'swipe') {
        put(expected);
        const x = Math.round(c.split * canvas.width);
        ctx.save();
        ctx.beginPath();
        ctx.rect(x, 0, canvas.width - x, canvas.height);
        ctx.clip();
        ctx.clearRect(x, 0, canvas.width - x, canvas.height);
        put(actual);
        ctx.restore();
        ctx.fillStyle = '#0969da';
        ctx.fillRect(x, 0, 1, canvas.height);
      } else if (c.mode === 'onion') {
        put(expected);
        ctx.globalAlpha = c.opacity;
        put(actual);
        ctx.globalAlpha = 1;
      } else if (c.mode === 'blink') {
        put(c.blinkPhase ? actual : expected);
      } else {
        put(diff);
      }
    }
    c.modeLabel.textContent = c.mode === 'blink' ? (c.blinkPhase ? 'actual' : 'expected')
      : c.mode === 'swipe' ? 'expected | actual' : c.mode === 'onion'
        ? `actual at ${Math.round(c.opacity * 100)} % over expected` : '';
    c.zoomLabel.textContent = `${Math.round(c.zoom * 100)} %`;
  }

  function setMode(i, mode) {
    const c = cases[i];
    if (!c || !MODES.includes(mode)) return;
    c.mode = mode;
    const n = mode === 'side' ? 3 : 1;
    c.stage.replaceChildren();
    c.canvases = [];
    const labels = mode === 'side' ? ['expected', 'actual', 'diff'] : [mode];
    for (let k = 0; k < n; ++k) {
      const canvas = el('canvas', { width: c.width, height: c.height, 'data-view': labels[k] });
      attachPointer(c, canvas);
      c.stage.appendChild(el('figure', {}, [el('figcaption', { text: labels[k] }), canvas]));
      c.canvases.push(canvas);
    }
    c.slider.hidden = !(mode === 'swipe' || mode === 'onion');
    c.slider.value = String(Math.round((mode === 'onion' ? c.opacity : c.split) * 100));
    for (const b of c.modeButtons) b.classList.toggle('on', b.dataset.mode === mode);
    clearInterval(c.blinkTimer);
    c.blinkTimer = 0;
    if (mode === 'blink') {
      c.blinkTimer = setInterval(() => { c.blinkPhase ^= 1; draw(c); }, 600);
    }
    draw(c);
  }

  // zoom by `factor` about the canvas point (px, py) (canvas pixels), clamped to 1/8 ... 64
  function zoomAt(i, factor, px, py) {
    const c = cases[i];
    const z = Math.min(64, Math.max(0.125, c.zoom * factor));
    const ix = c.ox + px / c.zoom, iy = c.oy + py / c.zoom;
    c.zoom = z;
    c.ox = ix - px / z;
    c.oy = iy - py / z;
    draw(c);
  }

  function fit(i) {
    const c = cases[i];
    c.zoom = 1;
    c.ox = 0;
    c.oy = 0;
    draw(c);
  }

  // the view on cluster k (x, y, w, h in image pixels) with a margin, zoomed in at most 16x
  function jumpToCluster(i, k) {
    const c = cases[i];
    const [x, y, w, h] = c.clusters[k];
    const z = Math.max(1, Math.min(16, Math.min(c.width / (w + 8), c.height / (h + 8))));
    c.zoom = z;
    c.ox = x + w / 2 - c.width / (2 * z);
    c.oy = y + h / 2 - c.height / (2 * z);
    draw(c);
  }

  function attachPointer(c, canvas) {
    const scale = (e) => {
      const r = canvas.getBoundingClientRect();
      return [(e.clientX - r.left) * canvas.width / r.width, (e.clientY - r.top) * canvas.height / r.height];
    };
    canvas.addEventListener('wheel', (e) => {
      e.preventDefault();
      const [px, py] = scale(e);
      zoomAt(c.index, e.deltaY < 0 ? 1.25 : 0.8, px, py);
    }, { passive: false });
    let drag = null;
    canvas.addEventListener('pointerdown', (e) => {
      drag = { at: scale(e), ox: c.ox, oy: c.oy };
      canvas.setPointerCapture(e.pointerId);
    });
    canvas.addEventListener('pointermove', (e) => {
      if (!drag) return;
      const [px, py] = scale(e);
      c.ox = drag.ox - (px - drag.at[0]) / c.zoom;
      c.oy = drag.oy - (py - drag.at[1]) / c.zoom;
      draw(c);
    });
    canvas.addEventListener('pointerup', () => { drag = null; });
  }

  function select(i) {
    const visible = cases.filter((c) => !c.section.hidden);
    if (!visible.length) return;
    i = Math.max(0, Math.min(cases.length - 1, i));
    if (current >= 0) cases[current].section.classList.remove('rv-current');
    current = i;
    cases[i].section.classList.add('rv-current');
    cases[i].section.scrollIntoView({ block: 'start' });
  }

  function step(d) {
    let i = current;
    do { i += d; } while (i >= 0 && i < cases.length && cases[i].section.hidden);
    if (i >= 0 && i < cases.length) select(i);
  }

  let failedOnly = false;
  function showFailedOnly(on) {
    failedOnly = on;
    for (const row of document.querySelectorAll('tr[data-status]')) {
      row.hidden = on && row.dataset.status !== 'failed';
    }
    for (const s of document.querySelectorAll('section[data-case]')) {
      s.hidden = on && !s.classList.contains('failed');
    }
  }

  // frame k of case i (a frames case) in the case's views: its kept expected, actual and diff
  async function showFrame(i, k) {
    const c = cases[i];
    const holder = c && c.section.querySelector(`.frame-images [data-frame="${k}"]`);
    if (!holder) return false;
    const role = (r) => holder.querySelector(`img[data-frame-role="${r}"]`);
    const [expected, actual, diff] = await Promise.all(['expected', 'actual', 'diff'].map((r) => loaded(role(r))));
    c.images = { expected, actual, diff };
    c.frame = k;
    const shown = [expected, actual, diff].filter(Boolean);
    c.width = Math.max(1, ...shown.map((m) => m.naturalWidth));
    c.height = Math.max(1, ...shown.map((m) => m.naturalHeight));
    for (const b of c.frameButtons) b.classList.toggle('rv-frame-current', Number(b.dataset.frame) === k);
    setMode(i, c.mode);
    return true;
  }

  async function approve(i) {
    const c = cases[i];
    if (!served || !c || c.approved) return;
    c.approveButton.disabled = true;
    c.approveStatus.textContent = 'approving...';
    try {
      const reply = await fetch('/api/approve', {
        method: 'POST',
        headers: { 'Content-Type': 'application/json', 'X-Phasespace-Token': served.token },
        body: JSON.stringify({ case: c.name }),
      });
      const body = await reply.json();
      if (!body.ok) throw new Error(body.error);
      c.approved = true;
      c.section.classList.add('rv-approved');
      c.approveStatus.textContent = `approved: ${body.written.join(', ')}`;
    } catch (e) {
      c.approveButton.disabled = false;
      c.approveStatus.textContent = `not approved: ${e.message}`;
    }
  }

  async function build(section, index) {
    const role = (r) => section.querySelector(`img[data-role="${r}"]`);
    const [expected, actual, diff] = await Promise.all(['expected', 'actual', 'diff'].map((r) => loaded(role(r))));
    const c = {
      index, section, name: section.dataset.case, kind: section.dataset.kind || '',
      images: { expected, actual, diff },
      width: Math.max(1, ...[expected, actual, diff].filter(Boolean).map((m) => m.naturalWidth)),
      height: Math.max(1, ...[expected, actual, diff].filter(Boolean).map((m) => m.naturalHeight)),
      clusters: JSON.parse(section.dataset.clusters || '[]'),
      mode: 'side', split: 0.5, opacity: 0.5, blinkPhase: 0, zoom: 1, ox: 0, oy: 0,
      canvases: [], approved: false,
    };
    cases[index] = c;
    c.frame = null;
    c.frameButtons = [...section.querySelectorAll('.strip button[data-frame]')];
    for (const b of c.frameButtons) {
      b.addEventListener('click', () => { select(index); showFrame(index, Number(b.dataset.frame)); });
    }
    // the views start on the first failing frame (the images the section's figures hold)
    const first = c.frameButtons.find((b) => b.classList.contains('failed') && b.classList.contains('shown'));
    if (first) {
      c.frame = Number(first.dataset.frame);
      first.classList.add('rv-frame-current');
    }
    c.modeButtons = MODES.map((m, k) => {
      const b = el('button', { type: 'button', 'data-mode': m, title: `key ${k + 1}`, text: `${k + 1} ${m}` });
      b.addEventListener('click', () => { select(index); setMode(index, m); });
      return b;
    });
    c.slider = el('input', { type: 'range', min: '0', max: '100', value: '50', class: 'rv-slider' });
    c.slider.addEventListener('input', () => {
      const v = Number(c.slider.value) / 100;
      if (c.mode === 'onion') c.opacity = v; else c.split = v;
      draw(c);
    });
    const zoomIn = el('button', { type: 'button', text: '+' });
    zoomIn.addEventListener('click', () => zoomAt(index, 2, c.width / 2, c.height / 2));
    const zoomOut = el('button', { type: 'button', text: '-' });
    zoomOut.addEventListener('click', () => zoomAt(index, 0.5, c.width / 2, c.height / 2));
    const fitButton = el('button', { type: 'button', text: '1:1' });
    fitButton.addEventListener('click', () => fit(index));
    c.zoomLabel = el('span', { class: 'rv-zoom' });
    c.modeLabel = el('span', { class: 'rv-label' });
    const clusterButtons = c.clusters.map((b, k) => {
      const btn = el('button', { type: 'button', title: `${b[2]}x${b[3]}+${b[0]}+${b[1]}`, text: `cluster ${k + 1}` });
      btn.addEventListener('click', () => jumpToCluster(index, k));
      return btn;
    });
    const bar = el('div', { class: 'rv-bar' }, [...c.modeButtons, c.slider, zoomOut, zoomIn, fitButton,
      c.zoomLabel, ...clusterButtons, c.modeLabel]);
    if (served && section.classList.contains('failed') && actual) {
      c.approveButton = el('button', { type: 'button', class: 'rv-approve', title: 'key a', text: 'approve' });
      c.approveButton.addEventListener('click', () => approve(index));
      c.approveStatus = el('span', { class: 'rv-approve-status' });
      bar.append(c.approveButton, c.approveStatus);
    }
    c.stage = el('div', { class: 'rv-stage' });
    const viewer = el('div', { class: 'rv-viewer' }, [bar, c.stage]);
    const figures = section.querySelector('.images');
    figures.hidden = true;
    figures.before(viewer);
    setMode(index, 'side');
  }

  function clusterList() {
    const byKind = new Map();
    for (const c of cases) {
      if (!c.section.classList.contains('failed')) continue;
      if (!byKind.has(c.kind)) byKind.set(c.kind, []);
      byKind.get(c.kind).push(c);
    }
    const nav = el('nav', { id: 'rv-kinds' }, [el('strong', { text: 'Failures by kind' })]);
    for (const [kind, list] of byKind) {
      const links = list.map((c) => {
        const a = el('a', { href: `#${c.section.id}`, text: c.name });
        a.addEventListener('click', () => select(c.index));
        return a;
      });
      const li = el('div', { class: 'rv-kind', 'data-kind': kind },
        [el('span', { text: `${KIND_LABELS[kind] || kind} (${list.length}): ` })]);
      links.forEach((a, k) => { if (k) li.append(', '); li.append(a); });
      nav.appendChild(li);
    }
    const toggle = el('label', {}, [el('input', { type: 'checkbox', id: 'rv-failed-only' })]);
    toggle.append(' show failed only (f)');
    toggle.firstChild.addEventListener('change', (e) => showFailedOnly(e.target.checked));
    nav.appendChild(toggle);
    nav.appendChild(el('div', { class: 'rv-keys', text: 'keys: j/k next/previous case, 1-5 modes' + (served ? ', a approve' : '') }));
    const h1 = document.querySelector('h1');
    h1.after(nav);
  }

  document.addEventListener('keydown', (e) => {
    if (e.target.closest && e.target.closest('input, textarea, select')) return;
    if (e.ctrlKey || e.metaKey || e.altKey) return;
    if (e.key === 'j') step(1);
    else if (e.key === 'k') step(-1);
    else if (e.key >= '1' && e.key <= '5' && current >= 0) setMode(current, MODES[Number(e.key) - 1]);
    else if (e.key === 'f') {
      const box = document.getElementById('rv-failed-only');
      box.checked = !box.checked;
      showFailedOnly(box.checked);
    } else if (e.key === 'a' && current >= 0) approve(current);
    else return;
    e.preventDefault();
  });

  const ready = (async () => {
    const sections = [...document.querySelectorAll('section[data-case]')];
    await Promise.all(sections.map((s, i) => build(s, i)));
    clusterList();
    if (cases.length) select(0);
  })();

  window.phasespaceReview = {
    ready, cases, modes: MODES,
    get current() { return current; },
    get failedOnly() { return failedOnly; },
    select, setMode, zoomAt, fit, jumpToCluster, approve, showFailedOnly, showFrame,
    // the RGBA of canvas pixel (x, y) of view k of case i
    pixel(i, k, x, y) {
      return [...cases[i].canvases[k].getContext('2d').getImageData(x, y, 1, 1).data];
    },
    blink(i, phase) { cases[i].blinkPhase = phase; draw(cases[i]); },
  };
})();
