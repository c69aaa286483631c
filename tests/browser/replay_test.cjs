// The real-browser test of `mloco replay --html`: writes the synthetic recording, turns it into a
// page, opens that page from disk in headless Chromium (Debian's /usr/bin/chromium, no network) and
// checks that it loads without script errors, that the frame count, event list and mode timeline match
// the recording, that the slider steps through the frames, and from screenshots that the robot is
// drawn where it projects and moves between two instants.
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
