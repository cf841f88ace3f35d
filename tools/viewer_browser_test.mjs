// viewer_browser_test.mjs SERVER_URL PAGE_FILE OUT DIR: drives Debian's headless Chromium (puppeteer-core from
// viewer/node_modules) on the viewer served by `mocap view OUT` at SERVER_URL and on the page it exported to
// PAGE_FILE (opened from disk), and checks what tools/viewer_test.sh lists; the server's path checks (`..` and
// symlinks out of the root refused, 127.0.0.1 only) run first. Screenshots go to DIR
// (<served|exported>_both.png, _a.png, _b.png, _skeleton.png). Prints "ok: ..." lines and exits 1 on the first
// failure.
//
// viewer_browser_test.mjs --real PAGE_FILE MARKERS_CSV BVH DIR: the page `mocap view FILE.c3d FILE.bvh --export`
// wrote, opened from disk: A's spheres equal the markers MARKERS_CSV (the C3D converted) has in the shown
// frames, B has the BVH's joints (ROOT, JOINT and End Site entries), drawn where they project.
import fs from 'node:fs';
import http from 'node:http';
import path from 'node:path';
import zlib from 'node:zlib';
import {launchChromium} from './headless_chromium.mjs';


const real = process.argv[2] === '--real';
const [serverUrl, pageFile, out, dir] = real ? [null, ...process.argv.slice(3, 5), process.argv[6]] : process.argv.slice(2);
const bvhFile = real ? process.argv[5] : null;
let name = real ? 'real' : 'served';

// A pixel counts as the skeleton's when each channel is within this of its (unlit) colour: antialiasing at an
// edge mixes it with the background, but the projected centre of a 22 mm joint sphere is several pixels inside.
const kSkeletonColourTolerance = 40;
// The page's angles are printed with 5 significant digits (apps/view_command.cc): 0.005 deg at most off
// for angles under 100 deg, 0.01 up to 180.
const kAngleToleranceDeg = 0.01;
// Rig cameras whose view is checked (each costs a screenshot and its decoding, about 0.4 s).
const kRigViews = 3;
// A pixel counts as background when each channel is within this of the background colour.
const kBackgroundTolerance = 6;

function fail(message) {
  console.log(`FAIL (${name}): ${message}`);
  process.exit(1);
}

// ---------- files ----------

function readCsv(file) {
  const lines = fs.readFileSync(file, 'utf8').split('\n').filter((l) => l.length);
  const header = lines[0].split(',');
  return lines.slice(1).map((l) => {
    const fields = l.split(',');
    return Object.fromEntries(header.map((h, i) => [h, fields[i]]));
  });
}

// Markers present in each frame of a markers.csv (a missing marker has no row).
function markersPerFrame(file) {
  const counts = new Map();
  for (const row of readCsv(file)) counts.set(Number(row.frame), (counts.get(Number(row.frame)) || 0) + 1);
  return counts;
}

// ---------- PNG (8-bit RGB or RGBA, not interlaced: what Chromium writes) ----------

function decodePng(buffer) {
  let offset = 8;
  let width = 0, height = 0, channels = 0;
  const idat = [];
  while (offset < buffer.length) {
    const length = buffer.readUInt32BE(offset);
    const type = buffer.toString('ascii', offset + 4, offset + 8);
    const data = buffer.subarray(offset + 8, offset + 8 + length);
    if (type === 'IHDR') {
      width = data.readUInt32BE(0);
      height = data.readUInt32BE(4);
      if (data[8] !== 8 || data[12] !== 0) fail('screenshot: not an 8-bit non-interlaced PNG');
      channels = {2: 3, 6: 4}[data[9]];
      if (!channels) fail(`screenshot: PNG colour type ${data[9]}`);
    } else if (type === 'IDAT') {
      idat.push(data);
    }
    offset += 12 + length;
  }
  const raw = zlib.inflateSync(Buffer.concat(idat));
  const stride = width * channels;
  const pixels = Buffer.alloc(height * stride);
  for (let y = 0; y < height; ++y) {
    const filter = raw[y * (stride + 1)];
    const line = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
    for (let x = 0; x < stride; ++x) {
      const a = x >= channels ? pixels[y * stride + x - channels] : 0;
      const b = y > 0 ? pixels[(y - 1) * stride + x] : 0;
      const c = x >= channels && y > 0 ? pixels[(y - 1) * stride + x - channels] : 0;
      let p = line[x];
      if (filter === 1) p += a;
      else if (filter === 2) p += b;
      else if (filter === 3) p += (a + b) >> 1;
      else if (filter === 4) {
        const e = a + b - c, pa = Math.abs(e - a), pb = Math.abs(e - b), pc = Math.abs(e - c);
        p += pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
      }
      pixels[y * stride + x] = p & 255;
    }
  }
  return {width, height, at: (x, y) => {
    const i = (Math.round(y) * width + Math.round(x)) * channels;
    return [pixels[i], pixels[i + 1], pixels[i + 2]];
  }};
}

const near = (p, q, tolerance) => p.every((v, i) => Math.abs(v - q[i]) <= tolerance);

// ---------- the server's own checks ----------

function get(host, port, urlPath) {
  return new Promise((resolve) => {
    const request = http.request({host, port, path: urlPath, timeout: 3000}, (response) => {
      response.resume();
      response.on('end', () => resolve(response.statusCode));
    });
    request.on('error', (e) => resolve(e.code));
    request.on('timeout', () => request.destroy(new Error('timeout')));
    request.end();
  });
}

async function serverChecks() {
  const {port} = new URL(serverUrl);
  const ok200 = await get('127.0.0.1', port, '/files/0/report.json');
  if (ok200 !== 200) fail(`/files/0/report.json: ${ok200}, expected 200`);
  for (const bad of ['/files/0/../../../../etc/passwd', '/files/0/takes/../../report.json',
                     '/files/0/%2e%2e/%2e%2e/etc/passwd']) {
    const status = await get('127.0.0.1', port, bad);
    if (status !== 403 && status !== 404 && status !== 400) fail(`${bad}: ${status}, expected 403`);
  }
  fs.symlinkSync('/etc', path.join(out, 'escape'));
  try {
    const status = await get('127.0.0.1', port, '/files/0/escape/passwd');
    if (status !== 403) fail(`a symlink out of the root (escape -> /etc): ${status}, expected 403`);
  } finally {
    fs.unlinkSync(path.join(out, 'escape'));
  }
  console.log('ok: .. in a URL and a symlink out of the root are refused, a file inside is served');
  // 127.0.0.2 is this machine too (loopback range): a server bound to 127.0.0.1 alone refuses it.
  const other = await get('127.0.0.2', port, '/api/index');
  if (other !== 'ECONNREFUSED') fail(`127.0.0.2:${port} answered ${other}: not bound to 127.0.0.1 only`);
  const hexPort = Number(port).toString(16).toUpperCase().padStart(4, '0');
  const listening = fs.readFileSync('/proc/net/tcp', 'utf8').split('\n').concat(
      fs.existsSync('/proc/net/tcp6') ? fs.readFileSync('/proc/net/tcp6', 'utf8').split('\n') : [])
      .map((l) => l.trim().split(/\s+/)).filter((f) => f[3] === '0A' && f[1] && f[1].endsWith(`:${hexPort}`));
  if (listening.length !== 1 || listening[0][1] !== `0100007F:${hexPort}`)
    fail(`listening sockets on port ${port}: ${JSON.stringify(listening.map((f) => f[1]))}, expected 127.0.0.1 only`);
  console.log('ok: listens on 127.0.0.1 only (127.0.0.2 refused, one listening socket 127.0.0.1)');
}

// ---------- the page ----------

async function main() {
  if (!real) await serverChecks();
  const profile = fs.mkdtempSync(path.join(dir, 'profile-'));
  const browser = await launchChromium(
      {userDataDir: profile, viewport: {width: 1400, height: 700}, extraArgs: ['--hide-scrollbars']});
  try {
    if (real) return await checkRealPage(browser, `file://${path.resolve(pageFile)}`);
    await checkPage(browser, serverUrl);
    name = 'exported';
    await checkPage(browser, `file://${path.resolve(pageFile)}`);
  } finally {
    await browser.close();
    fs.rmSync(profile, {recursive: true, force: true});
  }
}

async function openPage(browser, url, errors) {
  const page = await browser.newPage();
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(String(e)));
  page.on('requestfailed', (r) => errors.push(`request failed: ${r.url()}`));
  await page.goto(url, {waitUntil: 'load', timeout: 20000});
  await page.waitForFunction(() => window.mocapViewer && window.mocapViewer.ready, {timeout: 20000})
      .catch(() => fail(`the viewer never became ready; errors: ${errors.join('; ')}`));
  return page;
}

// Every joint in view is drawn in the skeleton's colour at (or next to) its projected pixel, with markers
// and frusta hidden; returns how many were checked.
async function checkSkeletonPixels(page, file, which) {
  await page.evaluate(() => { window.mocapViewer.setMarkersVisible(false); window.mocapViewer.setCamerasVisible(false); });
  const s = await page.evaluate(() => ({...window.mocapViewer, index: null}));
  await page.screenshot({path: file});
  const png = decodePng(fs.readFileSync(file));
  let checked = 0;
  for (const [label, joints] of [['A', s.jointsPxA], ['B', s.jointsPxB]]) {
    if (!which.includes(label)) continue;
    joints.forEach((p, j) => {
      if (!p) return;
      let hit = false;
      for (let dy = -1; dy <= 1 && !hit; ++dy)
        for (let dx = -1; dx <= 1 && !hit; ++dx) hit = near(png.at(p[0] + dx, p[1] + dy), s.skeletonColour, kSkeletonColourTolerance);
      if (!hit) fail(`${label} joint ${j} projects to (${p[0].toFixed(1)}, ${p[1].toFixed(1)}), whose pixel ${png.at(p[0], p[1])} is not the skeleton's ${s.skeletonColour}`);
      ++checked;
    });
  }
  await page.evaluate(() => { window.mocapViewer.setMarkersVisible(true); window.mocapViewer.setCamerasVisible(true); });
  return checked;
}

async function checkRealPage(browser, url) {
  const errors = [];
  const page = await openPage(browser, url, errors);
  const index = await page.evaluate(() => window.mocapViewer.index);
  const [takeA, takeB] = index.takes;
  const markers = markersPerFrame(out);  // MARKERS_CSV in this mode.
  for (const k of [0, Math.floor(takeA.num_frames / 2), takeA.num_frames - 1]) {
    await page.evaluate((f) => window.mocapViewer.seek(f), k);
    const v = await page.evaluate(() => window.mocapViewer.markersVisibleA);
    if (v !== (markers.get(k) || 0)) fail(`${takeA.name} frame ${k}: ${v} spheres, the file has ${markers.get(k) || 0} markers`);
    console.log(`ok (real): ${takeA.name} frame ${k}: ${v} spheres as the file`);
  }
  const bvhJoints = (fs.readFileSync(bvhFile, 'utf8').match(/^\s*(ROOT|JOINT|End Site)\b/gm) || []).length;
  const pxB = await page.evaluate(() => window.mocapViewer.jointsPxB);
  if (!takeB.skeleton || takeB.skeleton.joints.length !== bvhJoints || pxB.length !== bvhJoints)
    fail(`${takeB.name}: ${pxB.length} joints drawn, the BVH has ${bvhJoints}`);
  await page.screenshot({path: path.join(dir, 'real_both.png')});
  const checked = await checkSkeletonPixels(page, path.join(dir, 'real_skeleton.png'), ['B']);
  if (checked < bvhJoints / 2) fail(`only ${checked} of ${bvhJoints} joints of ${takeB.name} in view`);
  console.log(`ok (real): ${takeB.name}: ${bvhJoints} joints, ${checked} in view drawn where they project`);
  if (errors.length) fail(`console errors: ${errors.join('; ')}`);
  console.log('ok: no console errors (real)');
}

async function checkPage(browser, url) {
  const errors = [];
  {
    const page = await openPage(browser, url, errors);
    const index = await page.evaluate(() => window.mocapViewer.index);
    const comparison = index.comparisons[0];
    if (!comparison) fail('the page shows no comparison');
    const takeA = index.takes[comparison.a], takeB = index.takes[comparison.b];
    const markersA = markersPerFrame(path.join(out, 'takes', takeA.name, 'reconstruct', 'markers.csv'));
    const markersB = markersPerFrame(path.join(out, 'takes', takeB.name, 'reconstruct', 'markers.csv'));
    const cells = readCsv(path.join(out, 'compare', comparison.name, 'path.csv'))
        .map((r) => [Number(r.a_frame), Number(r.b_frame)]);

    // Seek to a few frames of A: B follows the path; the spheres are the markers present.
    for (const k of [0, Math.floor(takeA.num_frames / 3), takeA.num_frames - 1]) {
      await page.evaluate((f) => window.mocapViewer.seek(f), k);
      const s = await page.evaluate(() => ({...window.mocapViewer}));
      const expectedB = cells.find(([a]) => a === k)[1];
      if (s.frameA !== k) fail(`after seeking to ${k}, frame A is ${s.frameA}`);
      if (s.frameB !== expectedB) fail(`A at ${k}: B's frame is ${s.frameB}, the path says ${expectedB}`);
      if (s.markersVisibleA !== (markersA.get(k) || 0))
        fail(`A frame ${k}: ${s.markersVisibleA} marker spheres, the file has ${markersA.get(k) || 0} markers`);
      if (s.markersVisibleB !== (markersB.get(expectedB) || 0))
        fail(`B frame ${expectedB}: ${s.markersVisibleB} marker spheres, the file has ${markersB.get(expectedB) || 0}`);
      console.log(`ok (${name}): A ${k} -> B ${s.frameB} as the path; ${s.markersVisibleA} and ${s.markersVisibleB} spheres as the files`);
    }

    // The joint-angle curve: the Cardan angles that mocap ik wrote to euler_angles.csv for the same joint.
    await page.waitForFunction(() => window.mocapViewer.curve, {timeout: 10000});
    const curve = await page.evaluate(() => window.mocapViewer.curve);
    if (curve.angles_deg[0].length !== takeA.num_frames) fail(`the curve has ${curve.angles_deg[0].length} frames`);
    const euler = readCsv(path.join(out, 'takes', takeA.name, 'ik', 'euler_angles.csv'))
        .filter((r) => r.joint === curve.joint && r.order === curve.order);
    if (euler.length !== takeA.num_frames) fail(`euler_angles.csv has ${euler.length} rows of ${curve.joint} in ${curve.order}`);
    let worst = 0;
    for (const r of euler)
      for (let a = 0; a < 3; ++a) worst = Math.max(worst, Math.abs(curve.angles_deg[a][Number(r.frame)] - Number(r[`angle${a + 1}_deg`])));
    if (!(worst <= kAngleToleranceDeg)) fail(`${curve.joint}'s curve is ${worst} deg off euler_angles.csv`);
    console.log(`ok (${name}): ${curve.joint}'s angle curve within ${worst.toFixed(4)} deg of euler_angles.csv`);

    // Screenshots at the middle of A.
    const k = Math.floor(takeA.num_frames / 2);
    await page.evaluate((f) => window.mocapViewer.seek(f), k);
    await page.screenshot({path: path.join(dir, `${name}_both.png`)});
    const box = await page.evaluate(() => {
      const r = document.querySelector('#views').getBoundingClientRect();
      return {x: r.left, y: r.top, width: r.width, height: r.height};
    });
    const half = {...box, width: Math.floor(box.width / 2)};
    await page.screenshot({path: path.join(dir, `${name}_a.png`), clip: half});
    await page.screenshot({path: path.join(dir, `${name}_b.png`), clip: {...half, x: box.x + half.width}});

    // The skeleton where its joints project: markers and frusta hidden, every joint in view is drawn in the
    // skeleton's colour at (or next to) its projected pixel, and the top-right corner of each view is background.
    const file = path.join(dir, `${name}_skeleton.png`);
    const checked = await checkSkeletonPixels(page, file, ['A', 'B']);
    const png = decodePng(fs.readFileSync(file));
    const s = await page.evaluate(() => ({backgroundColour: window.mocapViewer.backgroundColour}));
    if (checked < 10) fail(`only ${checked} joints in view`);
    for (const x of [box.x + half.width - 4, box.x + box.width - 4]) {
      const corner = png.at(x, box.y + 4);
      if (!near(corner, s.backgroundColour, kBackgroundTolerance))
        fail(`the top-right corner of a view is ${corner}, not the background ${s.backgroundColour}`);
    }
    console.log(`ok (${name}): ${checked} joints drawn where they project; view corners are background`);
    // The view from the first kRigViews rig cameras (on the served page: the code is the same in both): the
    // joints are drawn where they project there too.
    let cameras = 0;
    const rigViews = name === 'served' ? index.cameras.slice(0, kRigViews) : [];
    for (const c of rigViews) {
      await page.evaluate((n) => window.mocapViewer.viewFrom(n), c.name);
      const inView = await checkSkeletonPixels(page, path.join(dir, `${name}_from_${c.name}.png`), ['A', 'B']);
      if (inView >= checked / 2) ++cameras;
    }
    await page.evaluate(() => window.mocapViewer.viewFrom(''));
    if (rigViews.length && cameras === 0) fail('no rig camera view shows the skeleton');
    if (rigViews.length) console.log(`ok (${name}): from ${cameras} of ${rigViews.length} rig cameras the joints are drawn where they project`);
    if (errors.length) fail(`console errors: ${errors.join('; ')}`);
    console.log(`ok: no console errors (${name})`);
    await page.close();

    // Links into the page (the pipeline report's): #take=NAME opens on that take alone, #compare=NAME on
    // that comparison's two takes.
    const last = index.takes[index.takes.length - 1];
    for (const [hash, a, b] of [[`#take=${encodeURIComponent(last.name)}`, last.name, null],
                                [`#compare=${encodeURIComponent(comparison.name)}`, takeA.name, takeB.name]]) {
      const linked = await openPage(browser, url + hash, errors);
      const shown = await linked.evaluate(() => [window.mocapViewer.shownA, window.mocapViewer.shownB]);
      if (shown[0] !== a || shown[1] !== b) fail(`${hash} shows ${shown}, expected ${a}, ${b}`);
      await linked.close();
    }
    if (errors.length) fail(`console errors: ${errors.join('; ')}`);
    console.log(`ok (${name}): #take= and #compare= links open on ${last.name} and ${comparison.name}`);
  }
}

main().catch((e) => fail(String(e && e.stack || e)));
