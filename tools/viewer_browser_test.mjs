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
// Joint frames: the rotation the page got for a joint carries its children's offsets (subject.json) to where
// their positions are. Positions are sent with 5 significant digits (5e-5 m off at most within 10 m), the
// quaternions to 5e-6 (5e-6 m over a 0.5 m offset): two positions and a rotation, 1.1e-4 m at most.
const kFrameOffsetToleranceM = 2e-4;
// The axes are unlit lines in pure red, green and blue drawn over everything; a pixel is an axis' when each
// channel is within this of its colour. Sampled at this share of the axis' length, away from the joint
// where the axes meet and from the axis' last pixel; 1-pixel lines, so the 3x3 pixels around the projection.
const kAxisColourTolerance = 40;
const kAxisSampleShare = 0.7;
// Axes cross each other and other joints' axes (a later line takes the pixel), so not every sample shows its
// own axis' colour; with frames on most do, with frames off almost none (the world axes at the origin are
// the only other such lines).
const kMinAxisHitShareOn = 0.8, kMaxAxisHitShareOff = 0.1;
// The overlay: B's root drawn where the formula puts it. Both are the same float math on the same numbers
// (the alignment rounded to 1e-6 in the index moves a point 2 m out by 2e-6 m, a thousandth of a pixel).
const kOverlayRootTolerancePx = 0.5;
// walk_a and walk_b are one subject's walk at 1.3 and 1.0 m/s (sim/procedural_motions.h: cadence 110
// steps/min, so steps of 0.71 and 0.55 m), B 60 deg off A's heading and 0.5 m aside (viewer_test.sh),
// matched by the d^p path. After the alignment only the gait's amplitude differs: the hips swing the legs
// through +-21.5 and +-16.9 deg (atan of half a step over a 0.9 m leg), 4.6 deg (0.08 rad) apart at most,
// which moves a knee (0.45 m down the leg) by 0.036 m, an ankle by 0.072 m and a toe by about 0.08 m: over
// the 23 joints an RMS of sqrt(2 (0.036^2 + 0.072^2 + 0.08^2) / 23) = 0.034 m. And the longer step lowers the
// pelvis, and every joint with it, by 0.9 (cos 16.9 - cos 21.5 deg) = 0.024 m more, which the alignment
// (rotation about y, translation on the floor) keeps: 0.041 m in all. Bound: 0.06 m RMS, that with half of
// it to spare.
const kOverlayRmsBoundM = 0.06;
// A ghost is an unlit grey point of several pixels centred on its projection: the pixel there is its colour
// but for the rasteriser's rounding.
const kGhostColourTolerance = 20;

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

// Per frame the [x, y, z] of each row of a markers.csv-format file (ghosts.csv).
function pointsPerFrame(file) {
  const points = new Map();
  for (const row of readCsv(file)) {
    const f = Number(row.frame);
    if (!points.has(f)) points.set(f, []);
    points.get(f).push([Number(row.x_m), Number(row.y_m), Number(row.z_m)]);
  }
  return points;
}

// p moved by d^p's transform: rotated about y by theta (x cos + z sin, -x sin + z cos), then by (x0, 0, z0).
function alignedPoint([x, y, z], [theta, x0, z0]) {
  return [x * Math.cos(theta) + z * Math.sin(theta) + x0, y, -x * Math.sin(theta) + z * Math.cos(theta) + z0];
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

// ---------- geometry ----------

// v rotated by the unit quaternion q = [x, y, z, w].
function rotate(q, v) {
  const [x, y, z, w] = q;
  const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
  const t = cross([x, y, z], v).map((c) => 2 * c);
  const u = cross([x, y, z], t);
  return v.map((c, i) => c + w * t[i] + u[i]);
}

// The CSS pixel of a world point in a view, from the page's projection times view matrix (column-major) and
// the view's [left, top, width, height]; null when behind the camera or outside the view.
function projectToPixel(m, viewport, p) {
  const clip = [0, 1, 2, 3].map((r) => m[r] * p[0] + m[4 + r] * p[1] + m[8 + r] * p[2] + m[12 + r]);
  if (!(clip[3] > 0)) return null;
  const [x, y, z] = clip.slice(0, 3).map((c) => c / clip[3]);
  if (Math.abs(x) > 1 || Math.abs(y) > 1 || Math.abs(z) > 1) return null;
  const [left, top, width, height] = viewport;
  return [left + (x + 1) / 2 * width, top + (1 - y) / 2 * height];
}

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

// Joint frames on (the page's toggle): each rotation the page got is the forward kinematics' (it carries the
// children's offsets in subject.json to where the children are), and the axes are drawn where they project
// from it: at kAxisSampleShare of each axis, the axis' colour with frames on, and not with frames off.
// offFile: a screenshot of the same frame and view with frames off, markers and frusta hidden.
async function checkJointFrames(page, file, offFile, subjectFile) {
  const subject = JSON.parse(fs.readFileSync(subjectFile, 'utf8'));
  const byName = new Map(subject.joints.map((j, i) => [j.name, i]));
  await page.evaluate(() => { window.mocapViewer.setMarkersVisible(false); window.mocapViewer.setCamerasVisible(false); });
  await page.evaluate(() => window.mocapViewer.setJointFrames(true));
  await page.screenshot({path: file});
  const shots = {false: decodePng(fs.readFileSync(offFile)), true: decodePng(fs.readFileSync(file))};
  const s = await page.evaluate(() => ({...window.mocapViewer, index: null}));
  await page.evaluate(() => { window.mocapViewer.setJointFrames(false); window.mocapViewer.setMarkersVisible(true); window.mocapViewer.setCamerasVisible(true); });
  let worstOffsetM = 0, offsets = 0;
  const hits = {false: 0, true: 0};
  let samples = 0;
  for (const side of ['A', 'B']) {
    const positions = s[`jointsWorld${side}`], rotations = s[`jointRotations${side}`];
    if (!positions.length) continue;
    if (rotations.length !== positions.length) fail(`${side}: ${rotations.length} joint rotations for ${positions.length} joints`);
    subject.joints.forEach((joint, c) => {
      if (joint.parent === null) return;
      const parent = byName.get(joint.parent);
      if (!positions[c] || !rotations[parent]) return;
      const carried = rotate(rotations[parent], joint.offset_m).map((v, i) => v + positions[parent][i]);
      worstOffsetM = Math.max(worstOffsetM, Math.hypot(...carried.map((v, i) => v - positions[c][i])));
      ++offsets;
    });
    rotations.forEach((q, j) => {
      if (!q) return;
      for (let k = 0; k < 3; ++k) {
        const axis = [0, 0, 0];
        axis[k] = s.frameAxisLengthM * kAxisSampleShare;
        const px = projectToPixel(s.viewProjection, s.viewportsPx[side], rotate(q, axis).map((v, i) => v + positions[j][i]));
        if (!px) continue;
        ++samples;
        for (const on of [false, true]) {
          let hit = false;
          for (let dy = -1; dy <= 1 && !hit; ++dy)
            for (let dx = -1; dx <= 1 && !hit; ++dx) hit = near(shots[on].at(px[0] + dx, px[1] + dy), s.frameAxisColours[k], kAxisColourTolerance);
          if (hit) ++hits[on];
        }
      }
    });
  }
  if (offsets < 10) fail(`only ${offsets} joints with a parent to check the frames' rotations with`);
  if (!(worstOffsetM <= kFrameOffsetToleranceM))
    fail(`a joint's rotation carries a child's offset ${worstOffsetM} m from the child, over ${kFrameOffsetToleranceM}`);
  if (samples < 30) fail(`only ${samples} axis samples in view`);
  if (hits[true] < kMinAxisHitShareOn * samples) fail(`frames on: ${hits[true]} of ${samples} axis samples show their axis' colour`);
  if (hits[false] > kMaxAxisHitShareOff * samples) fail(`frames off: ${hits[false]} of ${samples} axis samples show an axis' colour`);
  console.log(`ok (${name}): joint frames: rotations carry ${offsets} offsets to ${(worstOffsetM * 1e6).toFixed(0)} um; ` +
              `${hits[true]} of ${samples} axis samples in their colour (frames off: ${hits[false]})`);
}

// The overlay after d^p's alignment: at a few frames of A, the alignment applied is the index's for the path
// cell of the frame, B's root is drawn where the formula puts it, B's joints are within kOverlayRmsBoundM
// (RMS) of A's, and (in a screenshot) every B joint in view is drawn in B's or A's skeleton colour.
async function checkOverlay(page, comparison, takeA, cells) {
  if (!comparison.alignment || comparison.alignment.length !== cells.length)
    fail(`the comparison has ${comparison.alignment ? comparison.alignment.length : 'no'} alignments for ${cells.length} path cells`);
  let worstRms = 0, worstRootPx = 0, unaligned = Infinity;
  for (const k of [Math.floor(takeA.num_frames / 4), Math.floor(takeA.num_frames / 2), Math.floor(takeA.num_frames * 3 / 4)]) {
    await page.evaluate((f) => window.mocapViewer.seek(f), k);
    await page.evaluate(() => window.mocapViewer.setOverlay(true));
    const s = await page.evaluate(() => ({...window.mocapViewer, index: null}));
    const cell = cells.findIndex(([a]) => a === k);
    const t = comparison.alignment[cell];
    if (!s.overlay || !s.alignment || s.alignment.cell !== cell || s.alignment.theta_rad !== t[0] || s.alignment.x0_m !== t[1] || s.alignment.z0_m !== t[2])
      fail(`overlay at A ${k}: alignment ${JSON.stringify(s.alignment)}, the index's for cell ${cell} is ${t}`);
    const root = projectToPixel(s.viewProjection, s.viewportsPx.B, alignedPoint(s.jointsWorldB[0], t));
    if (!root || !s.jointsPxB[0]) fail(`overlay at A ${k}: B's root out of view`);
    worstRootPx = Math.max(worstRootPx, Math.hypot(root[0] - s.jointsPxB[0][0], root[1] - s.jointsPxB[0][1]));
    let sum = 0, sumUnaligned = 0;
    s.jointsWorldA.forEach((p, j) => {
      const q = alignedPoint(s.jointsWorldB[j], t);
      sum += p.reduce((acc, v, i) => acc + (v - q[i]) ** 2, 0);
      sumUnaligned += p.reduce((acc, v, i) => acc + (v - s.jointsWorldB[j][i]) ** 2, 0);
    });
    worstRms = Math.max(worstRms, Math.sqrt(sum / s.jointsWorldA.length));
    unaligned = Math.min(unaligned, Math.sqrt(sumUnaligned / s.jointsWorldA.length));
  }
  if (!(worstRootPx <= kOverlayRootTolerancePx)) fail(`overlay: B's root drawn ${worstRootPx} px from where the alignment puts it`);
  if (!(worstRms <= kOverlayRmsBoundM)) fail(`overlay: B's joints ${worstRms} m RMS from A's, over ${kOverlayRmsBoundM}`);
  let inView = 0, inB = 0;
  if (name === 'served') {  // Pixels on the served page (the code is the same in both).
  await page.evaluate(() => { window.mocapViewer.setMarkersVisible(false); window.mocapViewer.setCamerasVisible(false); });
  const file = path.join(dir, `${name}_overlay.png`);
  await page.screenshot({path: file});
  const png = decodePng(fs.readFileSync(file));
  const s = await page.evaluate(() => ({...window.mocapViewer, index: null}));
  for (const p of s.jointsPxB) {
    if (!p) continue;
    ++inView;
    let hitA = false, hitB = false;
    for (let dy = -1; dy <= 1; ++dy)
      for (let dx = -1; dx <= 1; ++dx) {
        const c = png.at(p[0] + dx, p[1] + dy);
        hitB = hitB || near(c, s.skeletonColourB, kSkeletonColourTolerance);
        hitA = hitA || near(c, s.skeletonColour, kSkeletonColourTolerance);
      }
    if (!hitA && !hitB) fail(`overlay: a B joint projects to (${p[0].toFixed(1)}, ${p[1].toFixed(1)}), whose pixel ${png.at(p[0], p[1])} is neither skeleton's`);
    if (hitB) ++inB;
  }
  if (inView < 10 || inB < inView / 4) fail(`overlay: ${inB} of ${inView} B joints in view drawn in B's colour`);
  }
  await page.evaluate(() => { window.mocapViewer.setOverlay(false); window.mocapViewer.setMarkersVisible(true); window.mocapViewer.setCamerasVisible(true); });
  console.log(`ok (${name}): overlay: B's root within ${worstRootPx.toFixed(3)} px of the formula's; B's joints ${(worstRms * 100).toFixed(1)} cm RMS ` +
              `from A's after the alignment (bound ${kOverlayRmsBoundM * 100} cm; ${unaligned.toFixed(2)} m before)` +
              (inView ? `; ${inB} of ${inView} B joints in B's colour` : ''));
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
    const ghostsA = pointsPerFrame(path.join(out, 'takes', takeA.name, 'reconstruct', 'ghosts.csv'));
    const ghostsB = pointsPerFrame(path.join(out, 'takes', takeB.name, 'reconstruct', 'ghosts.csv'));
    const ghostCount = (ghosts, f) => (ghosts.get(f) || []).length;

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

    // Ghosts: off at first; on, as many grey points in the shown frames as ghosts.csv has, each drawn at its
    // projected pixel (markers and frusta hidden), at A frames of 0 to 3 ghosts.
    if (await page.evaluate(() => window.mocapViewer.ghosts)) fail('ghosts are drawn at first');
    const ghostFrames = [1, 2, 3, 4].map((r) => Math.floor(takeA.num_frames / 2) - (Math.floor(takeA.num_frames / 2) % 4) + r);
    let ghostsChecked = 0;
    for (const k of ghostFrames) {
      await page.evaluate((f) => window.mocapViewer.seek(f), k);
      const off = await page.evaluate(() => [window.mocapViewer.ghostsVisibleA, window.mocapViewer.ghostsVisibleB]);
      if (off[0] || off[1]) fail(`ghosts off: ${off} drawn`);
      await page.evaluate(() => { window.mocapViewer.setGhosts(true); window.mocapViewer.setMarkersVisible(false); window.mocapViewer.setCamerasVisible(false); });
      const s = await page.evaluate(() => ({...window.mocapViewer, index: null}));
      if (s.ghostsVisibleA !== ghostCount(ghostsA, k) || s.ghostsVisibleB !== ghostCount(ghostsB, s.frameB))
        fail(`ghosts at A ${k}, B ${s.frameB}: ${s.ghostsVisibleA} and ${s.ghostsVisibleB} drawn, the files have ${ghostCount(ghostsA, k)} and ${ghostCount(ghostsB, s.frameB)}`);
      // Pixels on the served page at the frame of most ghosts (the code is the same in both).
      if (name !== 'served' || k % 4 !== 3) {
        await page.evaluate(() => { window.mocapViewer.setGhosts(false); window.mocapViewer.setMarkersVisible(true); window.mocapViewer.setCamerasVisible(true); });
        continue;
      }
      const file = path.join(dir, `${name}_ghosts.png`);
      await page.screenshot({path: file});
      const png = decodePng(fs.readFileSync(file));
      for (const [side, ghosts, f] of [['A', ghostsA, k], ['B', ghostsB, s.frameB]]) {
        for (const p of ghosts.get(f) || []) {
          const px = projectToPixel(s.viewProjection, s.viewportsPx[side], p);
          if (!px) continue;
          if (!near(png.at(px[0], px[1]), s.ghostColour, kGhostColourTolerance))
            fail(`${side} frame ${f}: the ghost at ${p} projects to (${px[0].toFixed(1)}, ${px[1].toFixed(1)}), whose pixel ${png.at(px[0], px[1])} is not the ghosts' ${s.ghostColour}`);
          ++ghostsChecked;
        }
      }
      await page.evaluate(() => { window.mocapViewer.setGhosts(false); window.mocapViewer.setMarkersVisible(true); window.mocapViewer.setCamerasVisible(true); });
    }
    if (name === 'served' && ghostsChecked < 3) fail(`only ${ghostsChecked} ghosts in view`);
    console.log(`ok (${name}): ghosts off at first; on, as many as ghosts.csv at A frames ${ghostFrames}` +
                (ghostsChecked ? `, ${ghostsChecked} drawn where they project` : ''));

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
    await checkJointFrames(page, path.join(dir, `${name}_frames.png`), file, path.join(out, 'subject', 'subject.json'));
    await checkOverlay(page, comparison, takeA, cells);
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
