// The episode viewer (`ffr view`, docs/viewer.md) in a real browser: Debian's Chromium,
// driven by puppeteer-core. The episodes are recorded here by the ffr binary under test
// (FFR_BIN), and every assertion compares the page with the episode files.
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, writeFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';
import { after, afterEach, before, describe, it } from 'node:test';
import puppeteer from 'puppeteer-core';

const ffr = process.env.FFR_BIN;
const chromium = process.env.CHROMIUM || '/usr/bin/chromium';
assert.ok(ffr, 'FFR_BIN must name the ffr binary');
const work = mkdtempSync(join(tmpdir(), 'ffr-web-'));
const run = (...args) => execFileSync(ffr, args, { stdio: ['ignore', 'pipe', 'pipe'] }).toString();
const episodeFile = (dir) => join(dir, 'episodes', 'episode_000.json');
const readEpisode = (file) => JSON.parse(readFileSync(file, 'utf8'));

// Greedy on r2phi at N = 12, evaluation seed 1000: a short episode with collisions.
const greedyDir = join(work, 'greedy');
run('rollout', '--controller', 'greedy', '--task', 'r2phi', '--episodes', '1', '--seed', '1000', '--out', greedyDir);
// Idle on the same episode: nothing moves, for side by side.
const idleDir = join(work, 'idle');
run('rollout', '--controller', 'idle', '--task', 'r2phi', '--episodes', '1', '--seed', '1000', '--out', idleDir,
  '--set', 'episode.t_max=80');
// N = 64, 300 steps of random actions: the scale target.
const bigDir = join(work, 'big');
run('rollout', '--controller', 'random', '--task', 'r2t', '--modules', '64', '--episodes', '1', '--seed', '3',
  '--out', bigDir);
// A task name and a label that are markup, to check that they stay text.
const hostile = readEpisode(episodeFile(greedyDir));
hostile.task = '</script><script>window.__injected = 1</script>';
hostile.controller = '<img src=x onerror="window.__injected = 2">';
const hostileFile = join(work, 'hostile.json');
writeFileSync(hostileFile, JSON.stringify(hostile));

const view = (out, ...episodes) => {
  run('view', ...episodes.flatMap((e) => ['--episode', e]), '--out', out);
  return out;
};
const greedyPage = view(join(work, 'greedy.html'), episodeFile(greedyDir));
const sideBySidePage = view(join(work, 'side.html'), episodeFile(greedyDir), episodeFile(idleDir));
const bigPage = view(join(work, 'big.html'), episodeFile(bigDir));
const hostilePage = view(join(work, 'hostile.html'), hostileFile);
const greedy = readEpisode(episodeFile(greedyDir));
const idle = readEpisode(episodeFile(idleDir));
const big = readEpisode(episodeFile(bigDir));

let browser;
before(async () => {
  browser = await puppeteer.launch({
    executablePath: chromium,
    headless: true,
    args: ['--no-sandbox', '--disable-gpu', '--window-size=1400,900'],
    defaultViewport: { width: 1400, height: 900, deviceScaleFactor: 1 },
  });
});
after(async () => {
  await browser?.close();
  rmSync(work, { recursive: true, force: true });
});

// Opens a page and collects everything it reports as an error. Each test's pages are
// closed after it, so that none goes on playing beside the next test's.
const opened = [];
afterEach(async () => {
  await Promise.all(opened.splice(0).map((page) => page.close()));
});
async function open(file, hash = '') {
  const page = await browser.newPage();
  opened.push(page);
  const errors = [];
  page.on('console', (message) => { if (message.type() === 'error') errors.push(message.text()); });
  page.on('pageerror', (error) => errors.push(String(error)));
  page.on('requestfailed', (request) => errors.push(`request failed: ${request.url()}`));
  await page.goto(pathToFileURL(file).href + hash, { waitUntil: 'load' });
  await page.waitForFunction(() => window.ffrViewer !== undefined);
  return { page, errors };
}

const pixel = (page, panel, x, y) => page.evaluate((p, wx, wy) => {
  const [cx, cy] = window.ffrViewer.toCanvas(p, wx, wy);
  const data = window.ffrViewer.canvas(p).getContext('2d').getImageData(Math.round(cx), Math.round(cy), 1, 1).data;
  return [data[0], data[1], data[2]];
}, panel, x, y);
const pageData = (page) => page.evaluate(() => JSON.parse(document.getElementById('ffr-data').textContent));
const rgb = (hex) => [1, 3, 5].map((k) => parseInt(hex.slice(k, k + 2), 16));
const frameAt = (episode, step) => episode.frames.filter((f) => f.step <= step).at(-1);
const inspector = (page) => page.evaluate(() => Object.fromEntries(
  [...document.querySelectorAll('#inspector tr[data-field]')].map((tr) => [tr.dataset.field,
    [...tr.querySelectorAll('td')].map((td) => td.textContent)])));
const shown = (page) => page.evaluate(() => ({
  step: Math.floor(window.ffrViewer.view.time), module: window.ffrViewer.view.module, hash: location.hash,
}));

// The fill a module at its recorded position must have under "colour by state".
function expectedFill(episode, frame, i, { palette, at_goal_distance: atGoal }) {
  if (frame.terminated.includes(i)) return rgb(palette.terminated.fill);
  const [gx, gy] = episode.goals[i];
  if (Math.hypot(frame.x[i] - gx, frame.y[i] - gy) <= atGoal) return rgb(palette.at_goal.fill);
  return rgb(palette.moving.fill);
}
// Modules whose centre no other module's disk or ring covers.
function clearModules(frame) {
  const clear = [];
  for (let i = 0; i < frame.x.length; ++i) {
    let nearest = Infinity;
    for (let j = 0; j < frame.x.length; ++j) {
      if (j !== i) nearest = Math.min(nearest, Math.hypot(frame.x[i] - frame.x[j], frame.y[i] - frame.y[j]));
    }
    if (nearest > 0.8) clear.push(i);
  }
  return clear;
}

describe('ffr view in Chromium', () => {
  it('draws each module at its recorded position when seeking', async () => {
    const { page, errors } = await open(greedyPage);
    const data = await pageData(page);
    assert.deepEqual(rgb(data.palette.moving.fill), [70, 130, 180], 'the film strips\' steel blue');
    assert.equal(data.at_goal_distance, 0.25, 'the film strips\' at-goal distance');
    const last = greedy.frames.at(-1).step;
    for (const step of [0, Math.floor(last / 2), last]) {
      await page.evaluate((s) => window.ffrViewer.seek(s), step);
      const frame = frameAt(greedy, step);
      const modules = clearModules(frame);
      assert.ok(modules.length >= 6, `step ${step}: too few modules stand clear to be checked`);
      for (const i of modules) {
        assert.deepEqual(await pixel(page, 0, frame.x[i], frame.y[i]), expectedFill(greedy, frame, i, data),
          `module ${i} at step ${step}`);
      }
    }
    // Where a module was at step 0 and no longer is, the background or a ghost shows.
    const start = greedy.frames[0], end = greedy.frames.at(-1);
    const moved = clearModules(start).find((i) => end.x.every((x, j) => Math.hypot(start.x[i] - x, start.y[i] - end.y[j]) > 0.8));
    assert.ok(moved !== undefined, 'some module must leave its start for the check');
    assert.notDeepEqual(await pixel(page, 0, start.x[moved], start.y[moved]), expectedFill(greedy, start, moved, data));
    assert.deepEqual(errors, []);
  });

  it('fills the inspector with the recorded values of the clicked module', async () => {
    const { page, errors } = await open(greedyPage);
    const step = 8;
    await page.evaluate((s) => window.ffrViewer.seek(s), step);
    const frame = frameAt(greedy, step);
    const i = clearModules(frame)[0];
    const [cx, cy] = await page.evaluate((x, y) => window.ffrViewer.toCanvas(0, x, y), frame.x[i], frame.y[i]);
    const box = await (await page.$('canvas')).boundingBox();
    await page.mouse.click(box.x + cx, box.y + cy);
    assert.equal((await shown(page)).module, i);
    const fields = await inspector(page);
    assert.equal(fields.position[0], `(${frame.x[i].toFixed(3)}, ${frame.y[i].toFixed(3)})`);
    assert.ok(fields.velocity[0].startsWith(`(${frame.vx[i].toFixed(3)}, ${frame.vy[i].toFixed(3)})`), fields.velocity[0]);
    const [gx, gy] = greedy.goals[i];
    assert.equal(fields.distance[0], Math.hypot(frame.x[i] - gx, frame.y[i] - gy).toFixed(3));
    assert.equal(fields.parent[0], frame.parents[i] < 0 ? 'none' : String(frame.parents[i]));
    assert.equal(fields.target_parent[0], greedy.target_parents[i] < 0 ? 'none' : String(greedy.target_parents[i]));
    assert.equal(fields.coordination[0], frame.coordination[i].toFixed(3));
    assert.equal(fields.reward[0], frame.reward[i].toFixed(4));
    const caused = greedy.events.filter((e) => e.cause === i);
    const links = await page.$$eval('#inspector a', (as) => as.map((a) => a.textContent));
    assert.deepEqual(links, caused.map((e) => `${e.kind} with ${e.other} at step ${e.step}`));
    assert.deepEqual(errors, []);
  });

  it('jumps to a conflict from its tick and from the inspector', async () => {
    const { page, errors } = await open(greedyPage);
    assert.ok(greedy.events.length > 0, 'the fixture episode must hold a conflict');
    const ticks = await page.$$('.tick');
    assert.equal(ticks.length, greedy.events.length);
    const event = greedy.events.at(-1);
    await ticks.at(-1).click();
    assert.deepEqual(await shown(page), { step: event.step, module: event.cause, hash: `#step=${event.step}&module=${event.cause}` });
    const colour = await page.evaluate((e) => getComputedStyle(e).backgroundColor, ticks.at(-1));
    const { palette } = await pageData(page);
    assert.equal(colour, `rgb(${rgb(palette[event.kind]).join(', ')})`);
    // The ring is drawn at the cause, at the conflict's step.
    const frame = frameAt(greedy, event.step);
    const ring = await page.evaluate((x, y, r) => {
      const [cx, cy] = window.ffrViewer.toCanvas(0, x + 1.3 * r, y);
      const d = window.ffrViewer.canvas(0).getContext('2d').getImageData(Math.round(cx), Math.round(cy), 1, 1).data;
      return [d[0], d[1], d[2]];
    }, frame.x[event.cause], frame.y[event.cause], greedy.radius);
    assert.deepEqual(ring, rgb(palette[event.kind]));
    await page.evaluate(() => window.ffrViewer.seek(0));
    const first = greedy.events.find((e) => e.cause === event.cause);
    await page.click('#inspector a');
    assert.equal((await shown(page)).step, first.step);
    assert.deepEqual(errors, []);
  });

  it('restores the step and the selection from a deep link', async () => {
    const { page, errors } = await open(greedyPage, '#step=20&module=5');
    assert.deepEqual(await shown(page), { step: 20, module: 5, hash: '#step=20&module=5' });
    assert.equal(await page.$eval('#scrub', (e) => e.value), '20');
    assert.equal((await inspector(page)).position[0],
      `(${frameAt(greedy, 20).x[5].toFixed(3)}, ${frameAt(greedy, 20).y[5].toFixed(3)})`);
    await page.evaluate(() => { location.hash = '#step=3&module=1'; });
    await page.waitForFunction(() => window.ffrViewer.view.time === 3);
    assert.equal((await shown(page)).module, 1);
    // Out-of-range or malformed values fall back rather than break the page.
    const other = await open(greedyPage, '#step=99999&module=banana');
    assert.deepEqual(await shown(other.page), { step: 0, module: -1, hash: '#step=0' });
    assert.deepEqual([...errors, ...other.errors], []);
  });

  it('steps, plays, pauses and jumps with the keys', async () => {
    const { page, errors } = await open(greedyPage, '#step=10');
    const last = greedy.frames.at(-1).step;
    await page.keyboard.press('ArrowRight');
    assert.equal((await shown(page)).step, 11);
    await page.keyboard.press('ArrowLeft');
    await page.keyboard.press('ArrowLeft');
    assert.equal((await shown(page)).step, 9);
    await page.keyboard.press('End');
    assert.equal((await shown(page)).step, last);
    await page.keyboard.press('Home');
    assert.equal((await shown(page)).step, 0);
    await page.select('#speed', '4');
    await page.keyboard.press(' ');
    // Wait for playback to pass step 5, however slowly the machine answers.
    await page.waitForFunction(() => window.ffrViewer.view.time >= 5, { timeout: 20000 });
    await page.keyboard.press(' ');
    const paused = await shown(page);
    assert.ok(paused.step >= 5, `space started playback (step ${paused.step})`);
    assert.equal(await page.evaluate(() => window.ffrViewer.view.playing), false);
    await new Promise((resolve) => setTimeout(resolve, 300));
    assert.equal((await shown(page)).step, paused.step, 'space pauses');
    assert.equal(paused.hash, `#step=${paused.step}`);
    // The buttons do what the keys do.
    await page.click('#forward');
    assert.equal((await shown(page)).step, paused.step + 1);
    await page.click('#back');
    await page.click('#back');
    assert.equal((await shown(page)).step, paused.step - 1);
    // With loop on, playback past the last step starts again from the first: playing from
    // last - 1, the view can only come to step 5 or less by wrapping round.
    await page.click('#loop');
    await page.click('#last');
    await page.click('#back');
    await page.click('#play');
    await page.waitForFunction(() => window.ffrViewer.view.playing && window.ffrViewer.view.time <= 5,
      { timeout: 20000 });
    assert.deepEqual(errors, []);
  });

  it('keeps side-by-side episodes in step on one timeline', async () => {
    const { page, errors } = await open(sideBySidePage);
    assert.equal(await page.evaluate(() => window.ffrViewer.panels), 2);
    const lastStep = Math.max(greedy.frames.at(-1).step, idle.frames.at(-1).step);
    assert.equal(await page.evaluate(() => window.ffrViewer.lastStep()), lastStep);
    const data = await pageData(page);
    for (const step of [5, greedy.frames.at(-1).step, lastStep]) {
      await page.evaluate((s) => window.ffrViewer.seek(s), step);
      for (const [p, episode] of [[0, greedy], [1, idle]]) {
        const frame = frameAt(episode, step);
        assert.equal((await page.evaluate((q, s) => window.ffrViewer.frame(q, s).step, p, step)), frame.step);
        for (const i of clearModules(frame).slice(0, 4)) {
          assert.deepEqual(await pixel(page, p, frame.x[i], frame.y[i]), expectedFill(episode, frame, i, data),
            `panel ${p}, module ${i}, step ${step}`);
        }
      }
    }
    const labels = await page.$$eval('figcaption .label', (es) => es.map((e) => e.textContent));
    assert.deepEqual(labels, ['greedy', 'idle']);
    assert.deepEqual(errors, []);
  });

  it('shows strings from the file as text, never as markup', async () => {
    const { page, errors } = await open(hostilePage);
    assert.equal(await page.evaluate(() => window.__injected), undefined);
    assert.ok((await page.$eval('#title', (e) => e.textContent)).includes(hostile.task));
    assert.equal(await page.$eval('figcaption .label', (e) => e.textContent), hostile.controller);
    assert.equal(await page.$$eval('img', (es) => es.length), 0);
    assert.equal(await page.evaluate(() => window.ffrViewer.lastStep()), greedy.frames.at(-1).step);
    assert.deepEqual(errors, []);
  });

  it('loads an N = 64, 300-step episode in under 1 s and plays it at 60 frames/s', async () => {
    assert.equal(big.modules, 64);
    assert.equal(big.frames.at(-1).step, 300);
    const { page, errors } = await open(bigPage);
    const loadMs = await page.evaluate(() => window.ffrViewer.stats.loadMs);
    await page.keyboard.press(' ');
    const begin = await page.evaluate(() => [performance.now(), window.ffrViewer.stats.frames]);
    await new Promise((resolve) => setTimeout(resolve, 2000));
    const [now, frames, drawMs] = await page.evaluate(() => [performance.now(), window.ffrViewer.stats.frames,
      window.ffrViewer.stats.drawMs]);
    const fps = ((frames - begin[1]) * 1000) / (now - begin[0]);
    console.log(`N = 64, 300 steps: loaded in ${loadMs.toFixed(0)} ms, played at ${fps.toFixed(1)} frames/s, ` +
      `the last frame drawn in ${drawMs.toFixed(1)} ms`);
    assert.ok(loadMs < 1000, `loaded in ${loadMs} ms`);
    assert.ok(fps >= 55, `played at ${fps} frames/s`);
    assert.deepEqual(errors, []);
  });
});
