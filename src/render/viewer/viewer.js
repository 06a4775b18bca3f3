// The episode viewer: every run's episode of one seed drawn side by side on one timeline.
// The page's data is the JSON that `ffr view` wrote into #ffr-data (docs/viewer.md): runs of
// episode records, the palette the film strips use, and the at-goal distance. Strings from
// the data only ever reach the page as text (textContent), never as markup.
const data = JSON.parse(document.getElementById('ffr-data').textContent);
const palette = data.palette;
const TRAIL_STEPS = 20;  // how many past steps a module's trail shows
const RING_STEPS = 5;    // how long a conflict ring stays after its step

const $ = (id) => document.getElementById(id);
const element = (tag, text, className) => {
  const e = document.createElement(tag);
  if (text !== undefined) e.textContent = text;
  if (className) e.className = className;
  return e;
};
const fixed = (x, digits = 2) => (Number.isFinite(x) ? x.toFixed(digits) : '–');

// One recorded episode, indexed by step. A step past the episode's end shows its last frame.
class Episode {
  constructor(record, label) {
    this.record = record;
    this.label = label;
    this.n = record.modules;
    this.frames = record.frames;  // in increasing step order (ffr view checks it)
    this.lastStep = this.frames[this.frames.length - 1].step;
    this.events = record.events;
  }
  // The last frame at or before `step`: a binary search, as a record need not hold every step.
  frame(step) {
    let lo = 0, hi = this.frames.length - 1;
    while (lo < hi) {
      const mid = (lo + hi + 1) >> 1;
      if (this.frames[mid].step <= step) lo = mid;
      else hi = mid - 1;
    }
    return this.frames[lo];
  }
  conflictsCausedBy(i, upToStep = Infinity) {
    return this.events.filter((e) => e.cause === i && e.step <= upToStep);
  }
}

// One canvas: an episode in world coordinates, fitted to the panel with a margin.
class Panel {
  constructor(run, parent) {
    this.run = run;
    this.figure = element('figure');
    this.caption = element('figcaption');
    const box = element('div', undefined, 'canvas-box');
    this.canvas = element('canvas');
    box.append(this.canvas);
    this.figure.append(this.caption, box);
    parent.append(this.figure);
    this.context = this.canvas.getContext('2d', { alpha: false });
    this.canvas.addEventListener('click', (event) => this.click(event));
  }
  show(episode) {
    this.episode = episode;
    const r = episode.record;
    const m = r.metrics;
    this.caption.replaceChildren(element('span', this.run.label, 'label'),
      element('span', `MC ${fixed(m.congruence, 1)} · AT ${fixed(m.average_time)} · CR ${fixed(m.conflict_rate, 1)} · ${m.steps} steps`));
    let lo = [Infinity, Infinity], hi = [-Infinity, -Infinity];
    const include = (x, y) => {
      lo = [Math.min(lo[0], x), Math.min(lo[1], y)];
      hi = [Math.max(hi[0], x), Math.max(hi[1], y)];
    };
    for (const g of r.goals) include(g[0], g[1]);
    for (const f of r.frames) for (let i = 0; i < f.x.length; ++i) include(f.x[i], f.y[i]);
    const pad = 2 * r.radius;
    this.bounds = { x0: lo[0] - pad, y0: lo[1] - pad, x1: hi[0] + pad, y1: hi[1] + pad };
    this.resize();
  }
  resize() {
    const ratio = window.devicePixelRatio || 1;
    const w = Math.max(1, Math.round(this.canvas.clientWidth * ratio));
    const h = Math.max(1, Math.round(this.canvas.clientHeight * ratio));
    if (this.canvas.width !== w || this.canvas.height !== h) {
      this.canvas.width = w;
      this.canvas.height = h;
    }
    const b = this.bounds;
    this.scale = Math.min(w / (b.x1 - b.x0), h / (b.y1 - b.y0));
    this.offset = [(w - this.scale * (b.x1 - b.x0)) / 2, (h - this.scale * (b.y1 - b.y0)) / 2];
  }
  // World (y up) to canvas pixels (y down).
  toCanvas(x, y) {
    const b = this.bounds;
    return [this.offset[0] + (x - b.x0) * this.scale, this.canvas.height - this.offset[1] - (y - b.y0) * this.scale];
  }
  positions(time) {
    const e = this.episode;
    const a = e.frame(Math.floor(time)), b = e.frame(Math.ceil(time));
    const u = time - Math.floor(time);
    const p = new Array(e.n);
    for (let i = 0; i < e.n; ++i) p[i] = [a.x[i] + u * (b.x[i] - a.x[i]), a.y[i] + u * (b.y[i] - a.y[i])];
    return p;
  }
  moduleAt(px, py) {
    const p = this.positions(view.time);
    const radius = this.episode.record.radius * this.scale;
    let best = -1, bestDistance = Infinity;
    for (let i = 0; i < p.length; ++i) {
      const [x, y] = this.toCanvas(p[i][0], p[i][1]);
      const d = Math.hypot(px - x, py - y);
      if (d <= radius && d < bestDistance) [best, bestDistance] = [i, d];
    }
    return best;
  }
  click(event) {
    const rect = this.canvas.getBoundingClientRect();
    const px = (event.clientX - rect.left) * (this.canvas.width / rect.width);
    const py = (event.clientY - rect.top) * (this.canvas.height / rect.height);
    select(this.moduleAt(px, py));
  }
  fill(i, frame, step) {
    const e = this.episode;
    if (view.colourBy === 'coordination') {
      const c = frame.coordination ? frame.coordination[i] : undefined;
      if (c === undefined) return [palette.terminated.fill, palette.terminated.outline];
      const [lo, hi] = coordinationRange;
      const u = hi > lo ? (c - lo) / (hi - lo) : 0.5;
      return [mix(palette.coordination_low, palette.coordination_high, u), palette.moving.outline];
    }
    if (view.colourBy === 'conflicts') {
      const caused = e.conflictsCausedBy(i, step).length;
      return [caused === 0 ? palette.moving.fill : mix(palette.few_conflicts, palette.collision, Math.min(1, (caused - 1) / 4)),
        palette.moving.outline];
    }
    if (frame.terminated.includes(i)) return [palette.terminated.fill, palette.terminated.outline];
    const g = e.record.goals[i];
    if (Math.hypot(frame.x[i] - g[0], frame.y[i] - g[1]) <= data.at_goal_distance) {
      return [palette.at_goal.fill, palette.at_goal.outline];
    }
    return [palette.moving.fill, palette.moving.outline];
  }
  draw(time) {
    this.resize();
    const c = this.context, e = this.episode, r = e.record;
    const step = Math.floor(time), frame = e.frame(step);
    const radius = r.radius * this.scale;
    const p = this.positions(time).map(([x, y]) => this.toCanvas(x, y));
    c.fillStyle = palette.background;
    c.fillRect(0, 0, this.canvas.width, this.canvas.height);
    // The target: links between goal slots, then the slots as ghost outlines.
    c.lineWidth = Math.max(1, radius * 0.12);
    c.strokeStyle = palette.target_link;
    c.beginPath();
    r.target_parents.forEach((parent, i) => {
      if (parent < 0) return;
      c.moveTo(...this.toCanvas(...r.goals[i]));
      c.lineTo(...this.toCanvas(...r.goals[parent]));
    });
    c.stroke();
    c.strokeStyle = palette.target_slot;
    c.setLineDash([radius * 0.3, radius * 0.2]);
    for (const g of r.goals) {
      const [x, y] = this.toCanvas(g[0], g[1]);
      c.beginPath();
      c.arc(x, y, radius, 0, 2 * Math.PI);
      c.stroke();
    }
    c.setLineDash([]);
    // Trails: where each module was over the last TRAIL_STEPS steps.
    c.strokeStyle = palette.trail;
    c.lineWidth = Math.max(1, radius * 0.1);
    c.beginPath();
    const trail = [];
    for (let s = Math.max(0, step - TRAIL_STEPS); s <= step; ++s) trail.push(e.frame(s));
    for (let i = 0; i < e.n; ++i) {
      trail.forEach((f, k) => {
        const [x, y] = this.toCanvas(f.x[i], f.y[i]);
        if (k === 0) c.moveTo(x, y);
        else c.lineTo(x, y);
      });
      c.lineTo(p[i][0], p[i][1]);
    }
    c.stroke();
    if (view.module >= 0 && view.module < e.n) {
      const g = this.toCanvas(...r.goals[view.module]);
      c.strokeStyle = palette.selection;
      c.setLineDash([radius * 0.25, radius * 0.25]);
      c.beginPath();
      c.moveTo(...p[view.module]);
      c.lineTo(...g);
      c.arc(g[0], g[1], radius, 0, 2 * Math.PI);
      c.stroke();
      c.setLineDash([]);
    }
    // The modules.
    c.lineWidth = Math.max(1, radius * 0.1);
    for (let i = 0; i < e.n; ++i) {
      const [fill, outline] = this.fill(i, frame, step);
      c.fillStyle = fill;
      c.strokeStyle = outline;
      c.beginPath();
      c.arc(p[i][0], p[i][1], radius * 0.95, 0, 2 * Math.PI);
      c.fill();
      c.stroke();
    }
    // Latch links, from each module's connector towards its parent; the centres stay clear.
    c.strokeStyle = palette.latch;
    c.fillStyle = palette.latch;
    c.lineWidth = Math.max(1.5, radius * 0.16);
    for (let i = 0; i < e.n; ++i) {
      const parent = frame.parents[i];
      if (parent < 0) continue;
      const [x0, y0] = p[i], [x1, y1] = p[parent];
      const d = Math.hypot(x1 - x0, y1 - y0) || 1;
      const ux = (x1 - x0) / d, uy = (y1 - y0) / d;
      c.beginPath();
      c.moveTo(x0 + ux * radius * 0.4, y0 + uy * radius * 0.4);
      c.lineTo(x1 - ux * radius * 0.55, y1 - uy * radius * 0.55);
      c.stroke();
      c.beginPath();
      c.arc(x1 - ux * radius * 0.55, y1 - uy * radius * 0.55, c.lineWidth, 0, 2 * Math.PI);
      c.fill();
    }
    // Conflict rings around the module that caused each conflict, for RING_STEPS steps.
    c.lineWidth = Math.max(2, radius * 0.18);
    for (const event of e.events) {
      if (event.step > step || step - event.step >= RING_STEPS) continue;
      c.globalAlpha = 1 - (step - event.step) / RING_STEPS;
      c.strokeStyle = palette[event.kind];
      c.beginPath();
      c.arc(p[event.cause][0], p[event.cause][1], radius * 1.3, 0, 2 * Math.PI);
      c.stroke();
    }
    c.globalAlpha = 1;
    if (view.module >= 0 && view.module < e.n) {
      c.strokeStyle = palette.selection;
      c.lineWidth = Math.max(2, radius * 0.14);
      c.beginPath();
      c.arc(p[view.module][0], p[view.module][1], radius * 1.12, 0, 2 * Math.PI);
      c.stroke();
    }
  }
}

function mix(a, b, u) {
  const parse = (hex) => [1, 3, 5].map((k) => parseInt(hex.slice(k, k + 2), 16));
  const [x, y] = [parse(a), parse(b)];
  return `rgb(${x.map((v, k) => Math.round(v + u * (y[k] - v))).join(',')})`;
}

const runs = data.runs;
const view = { episode: 0, time: 0, module: -1, playing: false, speed: 1, loop: false, colourBy: 'state' };
const panels = runs.map((run) => new Panel(run, $('panels')));
const stats = { frames: 0, drawMs: 0, loadMs: NaN };
let episodes = [];
let lastStep = 0;
// The range of coordination inputs over every episode shown: one colour, one α, in every panel.
let coordinationRange = [0, 0];

function showEpisode(k) {
  view.episode = k;
  episodes = runs.map((run) => new Episode(run.episodes[k], run.label));
  lastStep = Math.max(...episodes.map((e) => e.lastStep));
  coordinationRange = [Infinity, -Infinity];
  for (const e of episodes) {
    for (const f of e.frames) {
      for (const c of f.coordination || []) {
        coordinationRange = [Math.min(coordinationRange[0], c), Math.max(coordinationRange[1], c)];
      }
    }
  }
  episodes.forEach((e, p) => panels[p].show(e));
  $('episode').value = String(k);
  $('scrub').max = String(lastStep);
  $('title').textContent = `${data.title} · ${episodes[0].record.task} · seed ${episodes[0].record.seed} · ${episodes[0].n} modules`;
  document.title = $('title').textContent;
  drawTicks();
  if (view.module >= episodes[0].n) view.module = -1;
}

function drawTicks() {
  const box = $('ticks');
  box.replaceChildren();
  episodes.forEach((e, p) => {
    const row = element('div', undefined, 'tick-row');
    if (episodes.length > 1) row.append(element('span', runs[p].label, 'name'));
    for (const event of e.events) {
      const tick = element('button', undefined, 'tick');
      tick.style.left = `${(100 * event.step) / Math.max(1, lastStep)}%`;
      tick.style.background = palette[event.kind];
      tick.title = `${event.kind} caused by module ${event.cause} (with ${event.other}) at step ${event.step}`;
      tick.dataset.step = String(event.step);
      tick.dataset.kind = event.kind;
      tick.dataset.run = String(p);
      tick.addEventListener('click', () => seek(event.step, event.cause));
      row.append(tick);
    }
    box.append(row);
  });
}

function drawLegend() {
  const entries = view.colourBy === 'state'
    ? [['moving', palette.moving.fill], ['at its goal', palette.at_goal.fill], ['stopped', palette.terminated.fill]]
    : view.colourBy === 'coordination'
      ? [['lowest α', palette.coordination_low], ['highest α', palette.coordination_high]]
      : [['no conflict', palette.moving.fill], ['one', palette.few_conflicts], ['five or more', palette.collision]];
  const item = (name, style) => {
    const entry = element('span');
    const swatch = element('i');
    Object.assign(swatch.style, style);
    entry.append(swatch, name);
    return entry;
  };
  const items = [
    ...entries.map(([name, colour]) => item(name, { background: colour })),
    ...['collision', 'disintegration', 'closure'].map((kind) =>
      item(kind, { background: 'transparent', border: `2px solid ${palette[kind]}` })),
  ];
  $('legend').replaceChildren(...items);
}

function inspect() {
  const box = $('inspector');
  const i = view.module;
  if (i < 0) {
    box.replaceChildren(element('p', 'Click a module to inspect it.', 'hint'));
    return;
  }
  const step = Math.floor(view.time);
  const table = element('table');
  const head = element('tr');
  head.append(element('th', `module ${i}`));
  for (const e of episodes) head.append(element('th', e.label));
  table.append(head);
  const row = (name, cell, id) => {
    const tr = element('tr');
    tr.dataset.field = id;
    tr.append(element('th', name));
    for (const e of episodes) {
      const td = element('td');
      const value = cell(e, e.frame(step));
      if (value instanceof Node) td.append(value);
      else td.textContent = value;
      tr.append(td);
    }
    table.append(tr);
  };
  row('position', (e, f) => `(${fixed(f.x[i], 3)}, ${fixed(f.y[i], 3)})`, 'position');
  row('velocity', (e, f) => (f.vx ? `(${fixed(f.vx[i], 3)}, ${fixed(f.vy[i], 3)}) |v| ${fixed(Math.hypot(f.vx[i], f.vy[i]), 3)}` : 'not recorded'), 'velocity');
  row('distance to goal', (e, f) => fixed(Math.hypot(f.x[i] - e.record.goals[i][0], f.y[i] - e.record.goals[i][1]), 3), 'distance');
  row('parent', (e, f) => (f.parents[i] < 0 ? 'none' : String(f.parents[i])), 'parent');
  row('target parent', (e) => (e.record.target_parents[i] < 0 ? 'none' : String(e.record.target_parents[i])), 'target_parent');
  row('α (coordination)', (e, f) => (f.coordination ? fixed(f.coordination[i], 3) : 'not recorded'), 'coordination');
  row('reward', (e, f) => (f.reward ? fixed(f.reward[i], 4) : 'not recorded'), 'reward');
  row('state', (e, f) => (f.terminated.includes(i) ? 'stopped' : 'active'), 'state');
  row('conflicts caused', (e) => {
    const caused = e.conflictsCausedBy(i);
    if (caused.length === 0) return 'none';
    const list = element('ul');
    for (const event of caused) {
      const link = element('a', `${event.kind} with ${event.other} at step ${event.step}`);
      link.dataset.step = String(event.step);
      link.addEventListener('click', () => seek(event.step, i));
      const item = element('li');
      item.append(link);
      list.append(item);
    }
    return list;
  }, 'conflicts');
  box.replaceChildren(table);
}

function writeHash() {
  const parts = [`step=${Math.floor(view.time)}`];
  if (view.module >= 0) parts.push(`module=${view.module}`);
  if (runs[0].episodes.length > 1) parts.push(`episode=${view.episode}`);
  const hash = `#${parts.join('&')}`;
  if (location.hash !== hash) history.replaceState(null, '', hash);
}

function readHash() {
  const fields = new URLSearchParams(location.hash.slice(1));
  const integer = (name, lo, hi, fallback) => {
    const v = Number(fields.get(name));
    return fields.has(name) && Number.isInteger(v) && v >= lo && v <= hi ? v : fallback;
  };
  const k = integer('episode', 0, runs[0].episodes.length - 1, view.episode);
  if (k !== view.episode || episodes.length === 0) showEpisode(k);
  view.module = integer('module', 0, episodes[0].n - 1, -1);
  view.time = integer('step', 0, lastStep, 0);
  update();
}

let shownStep = -1;
function update() {
  const step = Math.floor(view.time);
  $('scrub').value = String(step);
  const dt = episodes[0].record.dt;
  $('clock').textContent = `step ${step} / ${lastStep} · t = ${(step * dt).toFixed(1)} s`;
  $('play').textContent = view.playing ? '⏸' : '▶';
  if (step !== shownStep || !view.playing) {
    shownStep = step;
    inspect();
    if (!view.playing) writeHash();
  }
  const begin = performance.now();
  for (const panel of panels) panel.draw(view.time);
  stats.drawMs = performance.now() - begin;
  stats.frames += 1;
}

function seek(step, module) {
  view.playing = false;
  view.time = Math.min(Math.max(0, Math.round(step)), lastStep);
  if (module !== undefined) view.module = module;
  update();
}

function select(module) {
  view.module = module;
  update();
}

let previous = null;
function animate(now) {
  if (view.playing) {
    if (previous !== null) {
      const stepsPerMs = view.speed / (1000 * episodes[0].record.dt);
      view.time += (now - previous) * stepsPerMs;
      if (view.time >= lastStep) {
        if (view.loop) view.time = 0;
        else [view.time, view.playing] = [lastStep, false];
      }
    }
    previous = now;
    update();
  } else {
    previous = null;
  }
  requestAnimationFrame(animate);
}

function togglePlay() {
  if (lastStep === 0) return;  // one frame: nothing to play
  if (!view.playing && Math.floor(view.time) >= lastStep) view.time = 0;
  view.playing = !view.playing;
  view.time = view.playing ? view.time : Math.floor(view.time);
  update();
}

if (runs[0].episodes.length > 1) {
  runs[0].episodes.forEach((record, k) => $('episode').append(element('option', `${k}: seed ${record.seed}`)));
  [...$('episode').options].forEach((option, k) => { option.value = String(k); });
} else {
  $('episode-choice').hidden = true;
}
$('episode').addEventListener('change', (event) => { showEpisode(Number(event.target.value)); seek(0); });
$('colour-by').addEventListener('change', (event) => { view.colourBy = event.target.value; drawLegend(); update(); });
$('speed').addEventListener('change', (event) => { view.speed = Number(event.target.value); });
$('loop').addEventListener('change', (event) => { view.loop = event.target.checked; });
$('scrub').addEventListener('input', (event) => seek(Number(event.target.value)));
$('play').addEventListener('click', togglePlay);
$('back').addEventListener('click', () => seek(Math.floor(view.time) - 1));
$('forward').addEventListener('click', () => seek(Math.floor(view.time) + 1));
$('first').addEventListener('click', () => seek(0));
$('last').addEventListener('click', () => seek(lastStep));
window.addEventListener('keydown', (event) => {
  if (event.target instanceof HTMLSelectElement || event.ctrlKey || event.altKey || event.metaKey) return;
  const actions = {
    ' ': togglePlay,
    ArrowLeft: () => seek(Math.floor(view.time) - 1),
    ArrowRight: () => seek(Math.floor(view.time) + 1),
    Home: () => seek(0),
    End: () => seek(lastStep),
  };
  const action = actions[event.key];
  if (!action) return;
  event.preventDefault();
  action();
});
// A clicked button keeps no focus, so that space always plays or pauses rather than
// pressing the last button clicked.
document.addEventListener('mousedown', (event) => { if (event.target.closest('button')) event.preventDefault(); });
window.addEventListener('hashchange', readHash);
window.addEventListener('resize', () => update());

drawLegend();
readHash();
// From the start of navigation to the first drawing: what loading the page costs.
stats.loadMs = performance.now();
requestAnimationFrame(animate);

// For the browser tests and for scripting the page from the console.
window.ffrViewer = {
  stats,
  view,
  seek,
  select,
  lastStep: () => lastStep,
  panels: panels.length,
  canvas: (p) => panels[p].canvas,
  toCanvas: (p, x, y) => panels[p].toCanvas(x, y),
  frame: (p, step) => panels[p].episode.frame(step),
};
