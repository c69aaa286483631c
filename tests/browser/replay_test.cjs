// The real-browser test of `mloco replay --html`: writes the synthetic recording, turns it into a
// page, opens that page from disk in headless Chromium (Debian's /usr/bin/chromium, no network) and
// checks that it loads without script errors, that the frame count, event list and mode timeline match
// the recording, that the slider steps through the frames, and from screenshots that the robot is
// drawn where it projects and moves between two instants. Then a synthetic 10 m walk: the follow
// camera is on by default and keeps the robot in view, smoothly, keeping the user's orbit; its button
// and key switch it off and on; the executed route lies on the ground, coloured by mode; walls
// between the camera and the robot are see-through.
// Usage: node replay_test.cjs --mloco BIN --fixture BIN --modules NODE_MODULES --out DIR
'use strict';
const { execFileSync } = require('node:child_process');
const fs = require('node:fs');
const os = require('node:os');
const path = require('node:path');
const zlib = require('node:zlib');

function argument(name) {
  const i = process.argv.indexOf(name);
  if (i < 0 || i + 1 >= process.argv.length) throw new Error(`missing ${name}`);
  return process.argv[i + 1];
}

const mloco = argument('--mloco');
const fixture = argument('--fixture');
const modules = argument('--modules');
const out = argument('--out');
const { chromium } = require(path.join(modules, 'playwright-core'));

let passed = 0;
let failed = 0;
function check(condition, what) {
  if (condition) {
    passed++;
    console.log(`ok   ${what}`);
  } else {
    failed++;
    console.log(`FAIL ${what}`);
  }
}

// Minimal PNG decoder for Chromium's screenshots: 8-bit RGB or RGBA, not interlaced.
function decodePng(buffer) {
  let offset = 8;
  let width = 0;
  let height = 0;
  let channels = 0;
  const idat = [];
  while (offset < buffer.length) {
    const length = buffer.readUInt32BE(offset);
    const type = buffer.toString('ascii', offset + 4, offset + 8);
    const data = buffer.subarray(offset + 8, offset + 8 + length);
    if (type === 'IHDR') {
      width = data.readUInt32BE(0);
      height = data.readUInt32BE(4);
      if (data[8] !== 8 || data[12] !== 0) throw new Error('unsupported PNG (bit depth or interlace)');
      channels = { 2: 3, 6: 4 }[data[9]];
      if (!channels) throw new Error('unsupported PNG colour type ' + data[9]);
    } else if (type === 'IDAT') idat.push(data);
    offset += 12 + length;
  }
  const raw = zlib.inflateSync(Buffer.concat(idat));
  const stride = width * channels;
  const pixels = Buffer.alloc(height * stride);
  for (let y = 0; y < height; y++) {
    const filter = raw[y * (stride + 1)];
    const line = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
    for (let x = 0; x < stride; x++) {
      const a = x >= channels ? pixels[y * stride + x - channels] : 0;
      const b = y > 0 ? pixels[(y - 1) * stride + x] : 0;
      const c = x >= channels && y > 0 ? pixels[(y - 1) * stride + x - channels] : 0;
      let v = line[x];
      if (filter === 1) v += a;
      else if (filter === 2) v += b;
      else if (filter === 3) v += (a + b) >> 1;
      else if (filter === 4) {
        const p = a + b - c;
        const pa = Math.abs(p - a);
        const pb = Math.abs(p - b);
        const pc = Math.abs(p - c);
        v += pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
      }
      pixels[y * stride + x] = v & 255;
    }
  }
  return {
    width,
    height,
    at: (x, y) => {
      const o = Math.round(y) * stride + Math.round(x) * channels;
      return [pixels[o], pixels[o + 1], pixels[o + 2]];
    },
  };
}

// Pixels in the square of half-width r around (x, y) that differ from colour `bg` by more than 30.
function differing(image, x, y, r, bg) {
  let n = 0;
  for (let dy = -r; dy <= r; dy++) {
    for (let dx = -r; dx <= r; dx++) {
      const px = Math.min(Math.max(x + dx, 0), image.width - 1);
      const py = Math.min(Math.max(y + dy, 0), image.height - 1);
      const p = image.at(px, py);
      if (Math.abs(p[0] - bg[0]) + Math.abs(p[1] - bg[1]) + Math.abs(p[2] - bg[2]) > 30) n++;
    }
  }
  return n;
}

function changed(a, b, x, y, r) {
  let n = 0;
  for (let dy = -r; dy <= r; dy++) {
    for (let dx = -r; dx <= r; dx++) {
      const p = a.at(x + dx, y + dy);
      const q = b.at(x + dx, y + dy);
      if (Math.abs(p[0] - q[0]) + Math.abs(p[1] - q[1]) + Math.abs(p[2] - q[2]) > 30) n++;
    }
  }
  return n;
}

const distance = (a, b) => Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
const minus = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];

// The walk (tests/browser/synthetic_recording.hpp, syntheticWalker): 10 m along +x in 20 s, biped
// then quadruped, over a 0.1 m patch at x 3-4 m and between walls at x 6-7 m.
async function cameraOffset(page) {
  const [camera, target] = await page.evaluate(() => [window.mlocoReplay.follow.camera(), window.mlocoReplay.follow.target()]);
  return minus(camera, target);
}

async function followChecks(context, html, problems) {
  const recording = html.replace(/\.html$/, '.bin');
  execFileSync(fixture, [recording, '--walk']);
  execFileSync(mloco, ['replay', recording, '--html', html]);
  const page = await context.newPage();
  page.on('console', (m) => {
    if (m.type() === 'error') problems.push('walk console: ' + m.text());
  });
  page.on('pageerror', (e) => problems.push('walk pageerror: ' + e.message));
  await page.goto('file://' + html);
  await page.waitForFunction(() => window.mlocoReplay && 'ready' in window.mlocoReplay, null, { timeout: 120000 });
  check(await page.evaluate(() => window.mlocoReplay.ready), 'walk: viewer started');
  check(await page.evaluate(() => window.mlocoReplay.longRun), 'walk: a long run');
  check(await page.evaluate(() => window.mlocoReplay.follow.enabled()), 'walk: followed by default');
  check(await page.$eval('#follow', (b) => b.classList.contains('on')), 'walk: the follow button shows on');
  const end = await page.evaluate(() => window.mlocoReplay.endTime);

  // The camera's target moves with the robot, and the robot stays inside the view.
  const trunkAt = async (t) => {
    await page.evaluate((t) => window.mlocoReplay.setTime(t), t);
    return page.evaluate(() => ({ target: window.mlocoReplay.follow.target(), trunk: window.mlocoReplay.project('trunk') }));
  };
  const view = await page.$eval('#view', (e) => {
    const r = e.getBoundingClientRect();
    return { left: r.left, top: r.top, right: r.right, bottom: r.bottom };
  });
  const inside = (p) => p.visible && p.x > view.left + 40 && p.x < view.right - 40 && p.y > view.top + 40 && p.y < view.bottom - 40;
  const first = await trunkAt(0);
  const last = await trunkAt(end);
  check(last.target[0] - first.target[0] > 9, `walk: the camera target moved ${(last.target[0] - first.target[0]).toFixed(2)} m along x`);
  let allInside = true;
  for (let t = 0; t <= end; t += 2.5) allInside = allInside && inside((await trunkAt(t)).trunk);
  check(allInside, 'walk: the trunk is inside the view at every 2.5 s');

  // Smooth: played frame by frame, the target's steps are those of the walk's 0.5 m/s, and its
  // second differences are far below those of the robot's bobbing and swaying centre.
  const motion = await page.evaluate(() => {
    const r = window.mlocoReplay;
    const dt = 1 / 30;
    const targets = [];
    const points = [];
    for (let t = r.startTime; t <= r.endTime; t += dt) {
      r.setTime(t, false);
      targets.push(r.follow.target());
      points.push(r.centre());
    }
    const worst = (list) => {
      let step = 0;
      let bend = 0;
      for (let k = 2; k < list.length; k++) {
        const d = [0, 1, 2].map((i) => list[k][i] - list[k - 1][i]);
        const e = [0, 1, 2].map((i) => list[k][i] - 2 * list[k - 1][i] + list[k - 2][i]);
        step = Math.max(step, Math.hypot(...d));
        bend = Math.max(bend, Math.hypot(...e));
      }
      return { step, bend };
    };
    return { target: worst(targets), centre: worst(points) };
  });
  check(motion.target.step < 1.3 * 0.5 / 30, `walk: the target's largest step is ${(motion.target.step * 1000).toFixed(1)} mm per frame`);
  check(
    motion.centre.bend > 0.002 && motion.target.bend < 0.15 * motion.centre.bend,
    `walk: the target bends ${(motion.target.bend * 1000).toFixed(2)} mm/frame^2, the robot's centre ${(motion.centre.bend * 1000).toFixed(2)}`,
  );

  // The user's orbit is kept: drag the view, then follow on; the camera's offset from its target holds.
  await trunkAt(4);
  const before = await cameraOffset(page);
  await page.mouse.move(500, 400);
  await page.mouse.down();
  await page.mouse.move(380, 340, { steps: 8 });
  await page.mouse.up();
  const dragged = await cameraOffset(page);
  check(distance(before, dragged) > 0.3, 'walk: dragging orbits the camera');
  const later = await trunkAt(12);
  const kept = await cameraOffset(page);
  check(distance(kept, dragged) < 1e-6, 'walk: the orbit is kept while following');
  check(inside(later.trunk), 'walk: after the orbit the robot is still in view');

  // The key and the button switch the follow off and on.
  await page.keyboard.press('f');
  check((await page.evaluate(() => window.mlocoReplay.follow.enabled())) === false, 'walk: key F switches the follow off');
  check(!(await page.$eval('#follow', (b) => b.classList.contains('on'))), 'walk: the button shows off');
  const parked = await trunkAt(0);
  check(distance(parked.target, later.target) < 1e-9, 'walk: with the follow off the camera stays');
  check(!inside(parked.trunk), 'walk: ... and the robot walks out of the view');
  await page.click('#follow');
  check(await page.evaluate(() => window.mlocoReplay.follow.enabled()), 'walk: the button switches it on again');
  await page.waitForFunction(
    () => {
      const r = window.mlocoReplay;
      const a = r.follow.target();
      const b = r.follow.point(r.currentTime());
      return Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]) < 0.01;
    },
    null,
    { timeout: 20000 },
  );
  check(inside(await page.evaluate(() => window.mlocoReplay.project('trunk'))), 'walk: the camera glided back to the robot');

  // The route on the ground: on the terrain (ground, then the patch's top), travelled part up to now.
  const track = await page.evaluate(() => {
    const r = window.mlocoReplay;
    r.setTime(r.endTime, false);
    const tr = r.track();
    const ground = [];
    const patch = [];
    const modes = new Set();
    for (let k = 0; k < tr.points; k++) {
      const p = tr.at(k);
      if (p[0] > 3.1 && p[0] < 3.9) patch.push(p[2]);
      else if (p[0] < 2.9 || p[0] > 4.1) ground.push(p[2]);
      modes.add(tr.mode(k));
    }
    r.setTime(r.endTime / 2 - 0.5, false);
    const half = r.track().drawn;
    return { points: tr.points, drawn: tr.drawn, half, ground, patch, modes: [...modes], first: tr.mode(0), last: tr.mode(tr.points - 1) };
  });
  check(track.points > 200 && track.drawn === track.points, `walk: the track has ${track.points} points, all drawn at the end`);
  check(track.half > 0.4 * track.points && track.half < 0.5 * track.points, `walk: half-way, ${track.half} of them are drawn`);
  check(track.ground.every((z) => Math.abs(z - 0.02) < 1e-4), 'walk: on the ground the track lies 2 cm above it');
  check(track.patch.length > 10 && track.patch.every((z) => Math.abs(z - 0.12) < 1e-4), 'walk: on the patch it lies 2 cm above its top');
  check(track.first === 0 && track.last === 1 && track.modes.length === 2, 'walk: the track carries the two modes');

  // In the picture: from above, the ribbon behind the robot in the biped's colour (the first of the
  // mode palette, #0072b2), and walls between the camera and the robot see-through.
  await page.evaluate(() => {
    window.mlocoReplay.lookFrom('chase');
    window.mlocoReplay.setTime(8);
  });
  const ribbon = await page.evaluate(() => window.mlocoReplay.projectPoint([2.5, 0, 0.02]));
  const shot = decodePng(await page.screenshot({ path: path.join(out, 'walk_t8.png') }));
  let blue = 0;
  for (let dy = -3; dy <= 3; dy++) {
    for (let dx = -3; dx <= 3; dx++) {
      const c = shot.at(ribbon.x + dx, ribbon.y + dy);
      if (Math.abs(c[0] - 0x00) + Math.abs(c[1] - 0x72) + Math.abs(c[2] - 0xb2) < 60) blue++;
    }
  }
  check(ribbon.visible && blue >= 6, `walk: the ribbon is drawn on the ground behind the robot (${blue} pixels)`);
  await page.evaluate(() => {
    window.mlocoReplay.setTime(13);
    window.mlocoReplay.lookFrom('side');
    window.mlocoReplay.setTime(13);
  });
  await page.screenshot({ path: path.join(out, 'walk_t13_side.png') });
  check((await page.evaluate(() => window.mlocoReplay.fadedWalls())) >= 1, 'walk: a wall between the camera and the robot is see-through');
  const bar = await page.$eval('#timeline', (e) => e.getBoundingClientRect().bottom);
  check(bar <= 800 && (await page.$$('#timeline .segment')).length === 2, 'walk: the mode timeline is in view with both modes');
  await page.close();
}

async function main() {
  fs.mkdirSync(out, { recursive: true });
  const recording = path.join(out, 'ape.bin');
  const html = path.join(out, 'ape.html');
  execFileSync(fixture, [recording]);
  // The summary gives the numbers the page must show.
  const summary = execFileSync(mloco, ['replay', recording], { encoding: 'utf8' });
  const frames = Number(/(\d+) frames/.exec(summary)[1]);
  const events = summary.split('\n').filter((l) => l.trim().startsWith('event'));
  const modes = summary.split('\n').filter((l) => l.trim().startsWith('mode'));
  execFileSync(mloco, ['replay', recording, '--html', html]);

  const executablePath = process.env.MLOCO_CHROMIUM || '/usr/bin/chromium';
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'mloco-chromium-'));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath,
    headless: true,
    viewport: { width: 1280, height: 800 },
    args: [
      '--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-component-update',
      '--disable-sync', '--no-first-run', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
    ],
  });
  const problems = [];
  const requests = [];
  try {
    await context.route('**/*', (route) => {
      const url = route.request().url();
      if (url.startsWith('file:')) return route.continue();
      requests.push(url);
      return route.abort();
    });
    const page = context.pages()[0] || (await context.newPage());
    page.on('console', (m) => {
      if (m.type() === 'error') problems.push('console: ' + m.text());
    });
    page.on('pageerror', (e) => problems.push('pageerror: ' + e.message));
    await page.goto('file://' + html);
    await page.waitForFunction(() => window.mlocoReplay && 'ready' in window.mlocoReplay, null, { timeout: 120000 });
    const ready = await page.evaluate(() => window.mlocoReplay.ready);
    check(ready === true, 'viewer started (window.mlocoReplay.ready)');
    if (!ready) throw new Error(await page.evaluate(() => window.mlocoReplay.error));

    check((await page.evaluate(() => window.mlocoReplay.frameCount)) === frames, `frame count is ${frames}`);
    const listed = await page.$$eval('#events li', (items) => items.map((li) => li.textContent));
    check(listed.length === events.length, `event list has ${events.length} entries (has ${listed.length})`);
    check(listed.some((t) => t.includes('release') && t.includes('right_hand releases b1')), 'event list shows the release');
    check(listed.some((t) => t.includes('fall')), 'event list shows the fall');
    const segments = await page.$$eval('#timeline .segment', (s) => s.map((e) => e.textContent));
    check(segments.length === modes.length && segments.includes('falling'), `mode timeline has ${modes.length} modes`);

    // Step the real slider with the keyboard.
    await page.focus('#slider');
    await page.keyboard.press('End');
    check((await page.evaluate(() => window.mlocoReplay.frameIndex())) === frames - 1, 'End key moves to the last frame');
    const end = await page.evaluate(() => [window.mlocoReplay.currentTime(), window.mlocoReplay.endTime]);
    check(Math.abs(end[0] - end[1]) < 1e-9, 'time at the last frame is the end time');
    await page.keyboard.press('Home');
    for (let i = 0; i < 10; i++) await page.keyboard.press('ArrowRight');
    check((await page.evaluate(() => window.mlocoReplay.frameIndex())) === 10, 'ten ArrowRight presses reach frame 10');
    const clock = await page.textContent('#clock');
    check(/^0\.1[67] s \/ 4\.00 s$/.test(clock), `clock reads ${clock}`);

    // Screenshots: the robot is drawn where its trunk projects, and it moves between t = 0 and t = 3.9 s.
    await page.evaluate(() => window.mlocoReplay.setTime(0));
    const trunk0 = await page.evaluate(() => window.mlocoReplay.project('trunk'));
    const shot0 = await page.screenshot({ path: path.join(out, 'replay_t0.png') });
    await page.evaluate(() => window.mlocoReplay.setTime(3.9));
    const trunk1 = await page.evaluate(() => window.mlocoReplay.project('trunk'));
    const shot1 = await page.screenshot({ path: path.join(out, 'replay_t3.9.png') });
    const a = decodePng(shot0);
    const b = decodePng(shot1);
    const background = [0xee, 0xf3, 0xf8];
    // Above the branches, left of the robot, the view shows only the clear colour.
    check(differing(a, 300, 110, 4, background) === 0, 'empty sky shows the background colour');
    const robot0 = differing(a, trunk0.x, trunk0.y, 6, background);
    const robot1 = differing(b, trunk1.x, trunk1.y, 6, background);
    check(robot0 > 120, `robot drawn at its trunk at t = 0 (${robot0}/169 pixels)`);
    check(robot1 > 120, `robot drawn at its trunk at t = 3.9 s (${robot1}/169 pixels)`);
    const moved = Math.hypot(trunk1.x - trunk0.x, trunk1.y - trunk0.y);
    check(moved > 40, `trunk moved ${moved.toFixed(0)} px on screen`);
    check(changed(a, b, Math.round(trunk0.x), Math.round(trunk0.y), 6) > 60, 'picture changed where the robot was');

    // Playing advances time.
    await page.evaluate(() => window.mlocoReplay.setTime(0));
    await page.click('#play');
    await page.waitForFunction(() => window.mlocoReplay.currentTime() > 0.05, null, { timeout: 30000 });
    await page.click('#play');
    check((await page.evaluate(() => window.mlocoReplay.currentTime())) > 0.05, 'play advances the time');

    check((await page.evaluate(() => window.mlocoReplay.longRun)) === false, 'the swing is a short run');
    check((await page.evaluate(() => window.mlocoReplay.follow.enabled())) === false, 'a short run is not followed');

    await followChecks(context, path.join(out, 'walk.html'), problems);

    check(problems.length === 0, 'no script errors' + (problems.length ? ': ' + problems.join(' | ') : ''));
    check(requests.length === 0, 'no network requests' + (requests.length ? ': ' + requests.join(' ') : ''));
  } finally {
    await context.close();
    fs.rmSync(profile, { recursive: true, force: true });
  }
}

main()
  .catch((error) => {
    failed++;
    console.log('FAIL ' + (error && error.stack ? error.stack : error));
  })
  .finally(() => {
    console.log(`${passed} passed, ${failed} failed`);
    process.exitCode = failed === 0 ? 0 : 1;
  });
