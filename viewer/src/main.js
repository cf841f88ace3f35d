// The mocap viewer: 3-D playback of a take's markers, its skeleton and the rig's cameras, and two takes side by
// side driven by one scrubber through their DTW path (path.csv of `mocap compare`), with the cost matrix beside.
//
// Data: `mocap view` serves /api/index and /api/take/<id>/frames?first=F&count=N (apps/view_command.cc); an
// exported page carries the same in window.MOCAP_EMBEDDED = {index, frames: [one all-frames reply per take]}.
// Frames are fetched in chunks of kChunkFrames around the shown frame, so a long take starts at once.
// World: Y up, metres (the project's frame); the floor grid has 1 m cells, the axes are 1 m long (x red,
// y green, z blue).
//
// Overlay: a comparison's index entry has per path cell the alignment [theta_rad, x0_m, z0_m] of B onto A
// (apps/view_alignment.h); the overlay draws B in A's view moved by that of the shown cell.
//
// Time: the scrubber holds A's frame k. With a comparison, B's frame is the b of the first path cell whose
// a is k (without such a cell, of the last cell before it, or at the start the first after it); without one, B shows the
// frame at the same time, round(k / rate_A * rate_B), clamped to B's frames.
//
// The test hook, window.mocapViewer (read by tools/viewer_browser_test.mjs):
//   index                      the /api/index reply (takes, comparisons, cameras)
//   ready                      true once the index is loaded and the shown frames of A and B are drawn
//   frameA, frameB             the frames shown (frameB null without B)
//   shownA, shownB             the names of the takes shown (shownB null without B); the page opens on
//                              the take or comparison its URL names (#take=NAME, #compare=NAME)
//   numFrames                  A's frame count
//   markersVisibleA, markersVisibleB   marker spheres drawn (markers present in the shown frame)
//   jointsPxA, jointsPxB       per joint [x, y] in CSS pixels of the page, or null when behind the camera
//                              or outside its view: where the joint's projection lies on the screen
//   skeletonColour, backgroundColour   [r, g, b] (0-255) of the skeleton (unlit) and of the background
//   errors                     messages of failed requests
//   seek(k)                    shows A's frame k (and B's by the rule above); resolves once drawn
//   setMarkersVisible(bool), setCamerasVisible(bool)   hide markers / camera frusta (for pixel checks)
//   jointFrames, setJointFrames(bool)   whether each joint's frame is drawn (key F): three axes of
//                              frameAxisLengthM from the joint along the frame's x, y, z in frameAxisColours
//   ghosts, setGhosts(bool)    whether the reconstruction's ghosts (its unnamed points, ghosts.csv) are drawn
//                              as grey points of ghostSizePx (key G; off at first); ghostsVisibleA/B: how
//                              many in the shown frames (0 when off)
//   overlay, setOverlay(bool)  B drawn over A after d^p's alignment of the shown path cell (key O; only for
//                              a comparison whose index entry has an alignment), B's skeleton in
//                              skeletonColourB; alignment: {cell, theta_rad, x0_m, z0_m} applied (null
//                              when off); jointsPxB are then B's joints after it, in A's view
//   jointsWorldA/B, jointRotationsA/B   per joint of the shown frame: [x, y, z] in the world (metres) and
//                              world_from_segment as [x, y, z, w], as the server sent them (null: missing)
//   viewProjection, viewportsPx   the camera's projection times view matrix (16 numbers, column-major) and
//                              each view's [left, top, width, height] in CSS pixels: world point -> pixel
//   indexLoadedMs, firstFrameMs    when the index was loaded and the first frames drawn (ms since navigation)
//   curve                      the joint-angle curve drawn: {joint, order, angles_deg: [3][A's frames]}
//   viewFrom(name)             the view from the rig camera of that name ('' or null: the orbit camera)
//   play(bool)                 starts or stops playback
//   drawsPerSecond             while playing: frames drawn in the last second, by the page's own timer
//                              (requestAnimationFrame time stamps); waitingForData counts the animation
//                              frames that had to show an older frame because its chunk was not loaded yet
import * as THREE from 'three';
import {OrbitControls} from 'three/addons/controls/OrbitControls.js';

const kChunkFrames = 512;
// The first frames a take shows come in a request of their own this small, ahead of their chunk: the cold
// start waits for a few kilobytes, not for the chunk's (tools/viewer_bench.sh, docs/BENCHMARKS.md).
const kFirstFetchFrames = 60;  // Half a second at 120 Hz: played while its chunk still comes.
const kBackground = 0x1c1f26;
const kSkeletonColour = 0xffc830;
const kSkeletonColourOverlaidB = 0x40c0ff;  // B's skeleton over A's in the overlay.
const kMarkerRadiusM = 0.015;
const kJointRadiusM = 0.022;
const kBoneRadiusM = 0.011;
const kResidualRedM = 0.005;  // Residual colour scale: green at 0, red at this and above.
const kFrameAxisM = 0.1;  // Length of a joint frame's axes.
const kFrameAxisColours = [0xff0000, 0x00ff00, 0x0000ff];  // x, y, z.
const kGhostColour = 0x9a9a9a;
const kGhostSizePx = 5;

const hook = {
  ready: false, frameA: 0, frameB: null, numFrames: 0, markersVisibleA: 0, markersVisibleB: 0,
  jointsPxA: [], jointsPxB: [], errors: [], drawsPerSecond: 0, waitingForData: 0,
  skeletonColour: hexToRgb(kSkeletonColour), backgroundColour: hexToRgb(kBackground),
  jointFrames: false, frameAxisLengthM: kFrameAxisM, frameAxisColours: kFrameAxisColours.map(hexToRgb),
  jointsWorldA: [], jointsWorldB: [], jointRotationsA: [], jointRotationsB: [],
  overlay: false, alignment: null, skeletonColourB: hexToRgb(kSkeletonColourOverlaidB),
  ghosts: false, ghostsVisibleA: 0, ghostsVisibleB: 0, ghostColour: hexToRgb(kGhostColour), ghostSizePx: kGhostSizePx,
};
window.mocapViewer = hook;
// Where the start's time goes (ms since navigation; tools/viewer_bench.mjs prints them): the bundle run,
// the renderer made, the index loaded, the first chunk of frames received, the first frames drawn.
hook.startTimings = {script_ms: performance.now()};

function hexToRgb(c) {
  return [(c >> 16) & 255, (c >> 8) & 255, c & 255];
}

// ---------- data ----------

const embedded = window.MOCAP_EMBEDDED || null;

async function fetchJson(url) {
  const response = await fetch(url);
  if (!response.ok) throw new Error(`${url}: HTTP ${response.status}`);
  return response.json();
}

function toFloat32(values) {
  const out = new Float32Array(values ? values.length : 0);
  if (values) for (let i = 0; i < values.length; ++i) out[i] = values[i] === null ? NaN : values[i];
  return out;
}

// A take's frames, fetched by chunks and kept.
class FrameSource {
  constructor(take, embeddedFrames) {
    this.take = take;
    this.chunks = new Map();    // chunk index -> {markers, residuals, joints} (Float32Array, NaN = missing)
    this.pending = new Map();   // chunk index -> Promise
    if (embeddedFrames) this.whole = this.convert(embeddedFrames);
  }
  convert(reply) {
    return {first: reply.first, count: reply.count, markers: toFloat32(reply.markers), residuals: toFloat32(reply.residuals_m),
            joints: toFloat32(reply.joints), jointRotations: toFloat32(reply.joint_rotations),
            ghosts: reply.ghosts ? reply.ghosts.map(toFloat32) : null};
  }
  load(chunk) {
    if (this.whole || this.chunks.has(chunk)) return Promise.resolve();
    if (!this.pending.has(chunk)) {
      const first = chunk * kChunkFrames;
      this.pending.set(chunk, fetchJson(`/api/take/${this.take.id}/frames?first=${first}&count=${kChunkFrames}`)
          .then((reply) => {
            this.chunks.set(chunk, this.convert(reply));
            hook.startTimings.first_chunk_ms ??= performance.now();
          })
          .catch((e) => { hook.errors.push(String(e)); })
          .finally(() => this.pending.delete(chunk)));
    }
    return this.pending.get(chunk);
  }
  // Ensures frame f and, once its chunk is in, the next; resolves once f is available. The first call
  // also fetches kFirstFetchFrames from f alone, and resolves with whichever comes first.
  ensure(f) {
    const chunk = Math.floor(f / kChunkFrames);
    const whole = this.load(chunk);
    if ((chunk + 1) * kChunkFrames < this.take.num_frames) whole.then(() => this.load(chunk + 1));
    if (this.whole || this.chunks.has(chunk) || this.headRequested) return whole;
    this.headRequested = true;
    const head = fetchJson(`/api/take/${this.take.id}/frames?first=${f}&count=${kFirstFetchFrames}`)
        .then((reply) => {
          this.head = this.convert(reply);
          hook.startTimings.first_chunk_ms ??= performance.now();
        })
        .catch((e) => { hook.errors.push(String(e)); });
    return Promise.race([head, whole]);
  }
  // {markers, residuals, joints, offset: index of the frame in them} or null when not loaded yet.
  frame(f) {
    if (this.whole) return {...this.whole, offset: f};
    const chunk = this.chunks.get(Math.floor(f / kChunkFrames));
    if (chunk) return {...chunk, offset: f - chunk.first};
    const head = this.head;
    return head && f >= head.first && f < head.first + head.count ? {...head, offset: f - head.first} : null;
  }
}

// ---------- scene ----------

const views = document.getElementById('views');
const renderer = new THREE.WebGLRenderer({antialias: false, preserveDrawingBuffer: true});
renderer.setPixelRatio(1);
views.appendChild(renderer.domElement);
renderer.setScissorTest(true);
hook.startTimings.renderer_ms = performance.now();

const camera = new THREE.PerspectiveCamera(45, 1, 0.05, 200);
camera.position.set(4.5, 2.8, 5.5);
const controls = new OrbitControls(camera, renderer.domElement);
controls.target.set(0, 0.9, 0);
controls.update();

const sphere = new THREE.SphereGeometry(1, 12, 8);
const cylinder = new THREE.CylinderGeometry(1, 1, 1, 8);

function segmentColour(name) {
  let h = 0;
  for (let i = 0; i < name.length; ++i) h = (h * 31 + name.charCodeAt(i)) >>> 0;
  return new THREE.Color().setHSL((h % 360) / 360, 0.75, 0.6);
}

function textSprite(text) {
  const canvas = document.createElement('canvas');
  canvas.width = 256;
  canvas.height = 64;
  const g = canvas.getContext('2d');
  g.fillStyle = '#cfe';
  g.font = '36px sans-serif';
  g.fillText(text, 4, 44);
  const sprite = new THREE.Sprite(new THREE.SpriteMaterial({map: new THREE.CanvasTexture(canvas), depthWrite: false}));
  sprite.scale.set(0.8, 0.2, 1);
  return sprite;
}

// Frusta of the rig's cameras, 0.4 m deep, with their names.
function cameraGroup(cameras) {
  const group = new THREE.Group();
  const depth = 0.4;
  for (const c of cameras) {
    const R = c.world_from_cam_R;
    const toWorld = (p) => new THREE.Vector3(
        R[0][0] * p[0] + R[0][1] * p[1] + R[0][2] * p[2] + c.centre_m[0],
        R[1][0] * p[0] + R[1][1] * p[1] + R[1][2] * p[2] + c.centre_m[1],
        R[2][0] * p[0] + R[2][1] * p[1] + R[2][2] * p[2] + c.centre_m[2]);
    const [w, h] = c.image_size_px;
    const corners = [[0, 0], [w - 1, 0], [w - 1, h - 1], [0, h - 1]].map(
        ([u, v]) => toWorld([(u - c.cx_px) / c.fx_px * depth, (v - c.cy_px) / c.fy_px * depth, depth]));
    const centre = toWorld([0, 0, 0]);
    const points = [];
    for (let i = 0; i < 4; ++i) points.push(centre, corners[i], corners[i], corners[(i + 1) % 4]);
    const geometry = new THREE.BufferGeometry().setFromPoints(points);
    group.add(new THREE.LineSegments(geometry, new THREE.LineBasicMaterial({color: 0x88aaff})));
    const label = textSprite(c.name);
    label.position.copy(centre).add(new THREE.Vector3(0, 0.2, 0));
    group.add(label);
  }
  return group;
}

// One take in its own scene: markers, skeleton, cameras, floor.
class TakeView {
  constructor(take, cameras, source) {
    this.take = take;
    this.source = source;
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(kBackground);
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x303040, 2.5));
    // The floor, the world axes and the frusta; and what the take shows, in `content` (moved as a whole by
    // the overlay's alignment).
    this.grid = new THREE.GridHelper(10, 10, 0x556070, 0x3a404c);
    this.scene.add(this.grid);
    this.axes = new THREE.AxesHelper(1);
    this.scene.add(this.axes);
    this.cameras = cameraGroup(cameras);
    this.scene.add(this.cameras);
    this.content = new THREE.Group();
    this.scene.add(this.content);
    this.skeletonMaterial = new THREE.MeshBasicMaterial({color: kSkeletonColour});
    const skeletonMaterial = this.skeletonMaterial;
    this.markers = [];
    this.markerGroup = new THREE.Group();
    this.content.add(this.markerGroup);
    if (take.markers) {
      take.markers.names.forEach((name, i) => {
        const segment = take.markers.segments[i];
        const material = new THREE.MeshLambertMaterial({color: segment ? segmentColour(segment) : 0xdddddd});
        const mesh = new THREE.Mesh(sphere, material);
        mesh.scale.setScalar(kMarkerRadiusM);
        mesh.userData = {name, segment, material, byName: material.color.clone()};
        mesh.visible = false;
        this.markers.push(mesh);
        this.markerGroup.add(mesh);
      });
    }
    if (take.ghosts) {
      const geometry = new THREE.BufferGeometry();
      geometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(Math.max(1, take.ghosts.max_per_frame) * 3), 3));
      this.ghostPoints = new THREE.Points(geometry, new THREE.PointsMaterial({color: kGhostColour, size: kGhostSizePx, sizeAttenuation: false}));
      this.ghostPoints.frustumCulled = false;
      this.ghostPoints.visible = false;
      this.content.add(this.ghostPoints);
    }
    this.numGhostsVisible = 0;
    this.joints = [];
    this.bones = [];
    this.jointPositions = [];
    if (take.skeleton) {
      take.skeleton.joints.forEach((name, j) => {
        const mesh = new THREE.Mesh(sphere, skeletonMaterial);
        mesh.scale.setScalar(kJointRadiusM);
        mesh.visible = false;
        this.joints.push(mesh);
        this.content.add(mesh);
        this.jointPositions.push(null);
        if (take.skeleton.parents[j] >= 0) {
          const bone = new THREE.Mesh(cylinder, skeletonMaterial);
          bone.visible = false;
          this.bones.push({bone, joint: j, parent: take.skeleton.parents[j]});
          this.content.add(bone);
        }
      });
      this.jointRotations = this.joints.map(() => null);
      this.frameAxes = frameAxesObject(this.joints.length);
      this.content.add(this.frameAxes);
    }
  }
  // Draws frame f; false when its data is not loaded yet.
  show(f, colourMode) {
    const data = this.source.frame(f);
    if (!data) return false;
    let visible = 0;
    this.markers.forEach((mesh, m) => {
      const i = (data.offset * this.markers.length + m) * 3;
      const x = data.markers[i];
      mesh.visible = Number.isFinite(x);
      if (!mesh.visible) return;
      ++visible;
      mesh.position.set(x, data.markers[i + 1], data.markers[i + 2]);
      const r = data.residuals[data.offset * this.markers.length + m];
      if (colourMode === 'residual' && Number.isFinite(r)) {
        mesh.userData.material.color.setRGB(Math.min(1, r / kResidualRedM), 1 - Math.min(1, r / kResidualRedM), 0.2);
      } else {
        mesh.userData.material.color.copy(mesh.userData.byName);
      }
    });
    this.numMarkersVisible = visible;
    if (this.ghostPoints) {
      const ghosts = data.ghosts ? data.ghosts[data.offset] : new Float32Array(0);
      const positions = this.ghostPoints.geometry.attributes.position;
      const n = Math.min(ghosts.length / 3, positions.count);
      positions.array.set(ghosts.subarray(0, n * 3));
      positions.needsUpdate = true;
      this.ghostPoints.geometry.setDrawRange(0, n);
      this.ghostPoints.visible = hook.ghosts && n > 0;
      this.numGhostsVisible = hook.ghosts ? n : 0;
    }
    const nj = this.joints.length;
    this.joints.forEach((mesh, j) => {
      const i = (data.offset * nj + j) * 3;
      const x = data.joints[i];
      mesh.visible = Number.isFinite(x);
      this.jointPositions[j] = mesh.visible ? new THREE.Vector3(x, data.joints[i + 1], data.joints[i + 2]) : null;
      if (mesh.visible) mesh.position.copy(this.jointPositions[j]);
    });
    if (this.frameAxes) this.showFrameAxes(data);
    const up = new THREE.Vector3(0, 1, 0);
    for (const {bone, joint, parent} of this.bones) {
      const a = this.jointPositions[joint], b = this.jointPositions[parent];
      bone.visible = !!(a && b) && a.distanceTo(b) > 1e-6;
      if (!bone.visible) continue;
      const d = new THREE.Vector3().subVectors(a, b);
      bone.position.copy(a).add(b).multiplyScalar(0.5);
      bone.quaternion.setFromUnitVectors(up, d.clone().normalize());
      bone.scale.set(kBoneRadiusM, d.length(), kBoneRadiusM);
    }
    return true;
  }
}

// Joint frames: per joint three segments of kFrameAxisM from the joint along its frame's x, y and z (the
// rotation world_from_segment the server sends), coloured kFrameAxisColours; one draw call for all joints.
function frameAxesObject(numJoints) {
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(numJoints * 18), 3));
  const colours = new Float32Array(numJoints * 18);
  for (let j = 0; j < numJoints; ++j)
    for (let k = 0; k < 3; ++k) {
      const c = new THREE.Color(kFrameAxisColours[k]);
      for (const end of [0, 1]) colours.set([c.r, c.g, c.b], ((j * 3 + k) * 2 + end) * 3);
    }
  geometry.setAttribute('color', new THREE.BufferAttribute(colours, 3));
  const lines = new THREE.LineSegments(geometry, new THREE.LineBasicMaterial({vertexColors: true, depthTest: false}));
  lines.renderOrder = 1;  // Over the skeleton: a frame is drawn where the joint is, inside its sphere.
  lines.frustumCulled = false;
  lines.visible = false;
  return lines;
}

TakeView.prototype.showFrameAxes = function(data) {
  const positions = this.frameAxes.geometry.attributes.position;
  const q = new THREE.Quaternion(), axis = new THREE.Vector3();
  this.joints.forEach((mesh, j) => {
    const i = (data.offset * this.joints.length + j) * 4;
    const p = this.jointPositions[j];
    const ok = p && Number.isFinite(data.jointRotations[i]);
    this.jointRotations[j] = ok ? [data.jointRotations[i], data.jointRotations[i + 1], data.jointRotations[i + 2], data.jointRotations[i + 3]] : null;
    if (ok) q.set(...this.jointRotations[j]);
    for (let k = 0; k < 3; ++k) {
      const at = (j * 3 + k) * 2;
      if (!ok) {  // Both ends at the origin: nothing drawn.
        positions.setXYZ(at, 0, 0, 0);
        positions.setXYZ(at + 1, 0, 0, 0);
        continue;
      }
      axis.set(k === 0 ? kFrameAxisM : 0, k === 1 ? kFrameAxisM : 0, k === 2 ? kFrameAxisM : 0).applyQuaternion(q).add(p);
      positions.setXYZ(at, p.x, p.y, p.z);
      positions.setXYZ(at + 1, axis.x, axis.y, axis.z);
    }
  });
  positions.needsUpdate = true;
  this.frameAxes.visible = hook.jointFrames;
};

// ---------- the page ----------

let index = null;
let viewA = null, viewB = null, comparison = null;
let overlay = false;  // B over A after d^p's alignment (a comparison with one): one view.
let frameA = 0;
let playing = false, playTimeS = 0;
const ui = {
  pick: document.getElementById('pick'), play: document.getElementById('play'),
  scrub: document.getElementById('scrub'), status: document.getElementById('status'),
  speed: document.getElementById('speed'), loop: document.getElementById('loop'),
  colour: document.getElementById('colour'), side: document.getElementById('side'),
  cost: document.getElementById('cost'), cursor: document.getElementById('cursor'),
  costinfo: document.getElementById('costinfo'), labelA: document.getElementById('labelA'),
  labelB: document.getElementById('labelB'), hover: document.getElementById('hover'),
  joint: document.getElementById('joint'), curve: document.getElementById('curve'),
  curvebox: document.getElementById('curvebox'), viewfrom: document.getElementById('viewfrom'),
  frames: document.getElementById('frames'), ghosts: document.getElementById('ghosts'),
  overlay: document.getElementById('overlay'), overlaybox: document.getElementById('overlaybox'),
};

// ---------- the view from a rig camera ----------

let orbitPose = null;  // The orbit camera's pose while a rig camera's view is shown.

// Puts the 3-D camera at rig camera c (null: back to the orbit). The rig camera frame has x right, y down,
// z forward; three.js cameras look down -z with y up, so their rotation is world_from_cam * diag(1, -1, -1).
// The vertical field of view is the rig camera's (2 atan(h / 2 fy)); its principal point and distortion
// are not modelled.
function viewFrom(c) {
  if (c && !orbitPose) orbitPose = {position: camera.position.clone(), quaternion: camera.quaternion.clone(), fov: camera.fov};
  if (c) {
    const R = c.world_from_cam_R;
    const m = new THREE.Matrix4().set(R[0][0], -R[0][1], -R[0][2], 0, R[1][0], -R[1][1], -R[1][2], 0,
                                      R[2][0], -R[2][1], -R[2][2], 0, 0, 0, 0, 1);
    camera.position.set(...c.centre_m);
    camera.quaternion.setFromRotationMatrix(m);
    camera.fov = 2 * Math.atan(c.image_size_px[1] / 2 / c.fy_px) * 180 / Math.PI;
    controls.enabled = false;
  } else if (orbitPose) {
    camera.position.copy(orbitPose.position);
    camera.quaternion.copy(orbitPose.quaternion);
    camera.fov = orbitPose.fov;
    orbitPose = null;
    controls.enabled = true;
  }
  camera.updateProjectionMatrix();
  render();
}

// ---------- joint-angle curves of A ----------

let curve = null;  // {joint, order, angles_deg: [3][frames]}

async function loadCurve(take, joint) {
  curve = null;
  try {
    curve = embedded ? embedded.angles[take.id][joint]
                     : await fetchJson(`/api/take/${take.id}/angles?joint=${joint}`);
  } catch (e) {
    hook.errors.push(String(e));
  }
  hook.curve = curve;
  drawCurve();
}

// The three Cardan angles of the selected joint over A's frames, with axes, ticks, a legend and the cursor.
function drawCurve() {
  const g = ui.curve.getContext('2d');
  const W = ui.curve.width, H = ui.curve.height;
  const left = 40, right = 8, top = 18, bottom = 30;
  g.clearRect(0, 0, W, H);
  if (!curve) return;
  const n = curve.angles_deg[0].length;
  let lo = Infinity, hi = -Infinity;
  for (const series of curve.angles_deg) for (const v of series) if (v !== null) { lo = Math.min(lo, v); hi = Math.max(hi, v); }
  if (!(hi > lo)) { lo -= 1; hi += 1; }
  const step = niceStep((hi - lo) / 4);
  lo = Math.floor(lo / step) * step;
  hi = Math.ceil(hi / step) * step;
  const x = (f) => left + (W - left - right) * (n > 1 ? f / (n - 1) : 0);
  const y = (v) => top + (H - top - bottom) * (1 - (v - lo) / (hi - lo));
  g.strokeStyle = '#000';
  g.fillStyle = '#000';
  g.font = '10px sans-serif';
  g.strokeRect(left, top, W - left - right, H - top - bottom);
  g.textAlign = 'right';
  for (let v = lo; v <= hi + 1e-9; v += step) {
    g.fillText(String(Math.round(v * 100) / 100), left - 3, y(v) + 3);
  }
  g.textAlign = 'center';
  const fstep = niceStep((n - 1) / 4 || 1);
  for (let f = 0; f < n; f += fstep) g.fillText(String(f), x(f), H - bottom + 12);
  g.fillText('frame of A', left + (W - left - right) / 2, H - 4);
  g.fillText(`${curve.joint}: Cardan angles (${curve.order}), deg`, W / 2, 12);
  const colours = ['#d22', '#22c', '#2a2'];
  curve.angles_deg.forEach((series, k) => {
    g.strokeStyle = colours[k];
    g.beginPath();
    let pen = false;
    series.forEach((v, f) => {
      if (v === null) { pen = false; return; }
      if (pen) g.lineTo(x(f), y(v)); else g.moveTo(x(f), y(v));
      pen = true;
    });
    g.stroke();
    g.fillStyle = colours[k];
    g.textAlign = 'left';
    g.fillText(`angle ${k + 1} (${curve.order[k]})`, left + 4 + 70 * k, top + 11);
  });
  g.strokeStyle = '#0aa';
  g.beginPath();
  g.moveTo(x(frameA), top);
  g.lineTo(x(frameA), H - bottom);
  g.stroke();
}

function niceStep(raw) {
  const p = Math.pow(10, Math.floor(Math.log10(raw)));
  for (const m of [1, 2, 5, 10]) if (m * p >= raw) return m * p;
  return 10 * p;
}

// The path cell for each frame of A by the rule in the header (its B frame is B's frame).
function pathLookup(cells, numFramesA) {
  const cellOfA = new Int32Array(numFramesA).fill(-1);
  cells.forEach(([a], i) => { if (a >= 0 && a < numFramesA && cellOfA[a] < 0) cellOfA[a] = i; });
  for (let a = 1; a < numFramesA; ++a) if (cellOfA[a] < 0) cellOfA[a] = cellOfA[a - 1];
  for (let a = numFramesA - 2; a >= 0; --a) if (cellOfA[a] < 0) cellOfA[a] = cellOfA[a + 1];
  return cellOfA;
}

function frameOfB(k) {
  if (!viewB) return null;
  if (comparison) return comparison.path[comparison.cellOfA[k]][1];
  const b = Math.round(k / viewA.take.frame_rate_hz * viewB.take.frame_rate_hz);
  return Math.max(0, Math.min(viewB.take.num_frames - 1, b));
}

function layout() {
  const w = views.clientWidth, h = views.clientHeight;
  renderer.setSize(w, h);
  camera.aspect = (viewB && !overlay ? w / 2 : w) / h;
  camera.updateProjectionMatrix();
}

function projectJoints(view, left, width, height) {
  const rect = renderer.domElement.getBoundingClientRect();
  view.content.updateMatrixWorld();
  return view.jointPositions.map((p) => {
    if (!p) return null;
    const v = p.clone().applyMatrix4(view.content.matrixWorld).project(camera);
    if (v.z < -1 || v.z > 1 || Math.abs(v.x) > 1 || Math.abs(v.y) > 1) return null;
    return [rect.left + left + (v.x + 1) / 2 * width, rect.top + (1 - v.y) / 2 * height];
  });
}

function render() {
  const w = views.clientWidth, h = views.clientHeight;
  const half = viewB && !overlay ? Math.floor(w / 2) : w;
  const leftB = overlay ? 0 : half;
  for (const [view, left] of [[viewA, 0], [viewB, leftB]]) {
    if (!view) continue;
    renderer.setViewport(left, 0, half, h);
    renderer.setScissor(left, 0, half, h);
    // Overlaid, B is drawn into A's picture, depth-tested against it.
    renderer.autoClear = !(overlay && view === viewB);
    renderer.render(view.scene, camera);
  }
  renderer.autoClear = true;
  hook.jointsPxA = viewA ? projectJoints(viewA, 0, half, h) : [];
  hook.jointsPxB = viewB ? projectJoints(viewB, leftB, half, h) : [];
  const rect = renderer.domElement.getBoundingClientRect();
  hook.viewportsPx = {A: [rect.left, rect.top, half, h], B: viewB ? [rect.left + leftB, rect.top, half, h] : null};
  hook.viewProjection = new THREE.Matrix4().multiplyMatrices(camera.projectionMatrix, camera.matrixWorldInverse).elements.slice();
  for (const [view, side] of [[viewA, 'A'], [viewB, 'B']]) {
    hook[`jointsWorld${side}`] = view ? view.jointPositions.map((p) => p && p.toArray()) : [];
    hook[`jointRotations${side}`] = view && view.jointRotations ? view.jointRotations.slice() : [];
  }
}

function updateStatus() {
  const t = frameA / viewA.take.frame_rate_hz;
  let text = `A ${frameA} / ${viewA.take.num_frames - 1}  ${t.toFixed(3)} s`;
  if (viewB) text += `   B ${hook.frameB}`;
  ui.status.textContent = text;
  ui.scrub.value = String(frameA);
  if (curve) drawCurve();
  if (comparison && ui.cost.naturalWidth) {
    const vp = index.cost_plot_viewport;
    const na = viewA.take.num_frames, nb = viewB.take.num_frames;
    const x = vp[0] + (vp[1] - vp[0]) * (hook.frameB + 0.5) / nb;
    const y = 1 - (vp[2] + (vp[3] - vp[2]) * (frameA + 0.5) / na);
    ui.cursor.style.left = `${x * ui.cost.clientWidth}px`;
    ui.cursor.style.top = `${y * ui.cost.clientHeight}px`;
  }
}

let drawn = false;
function draw() {
  const colour = ui.colour.value;
  const fb = frameOfB(frameA);
  const okA = viewA.show(frameA, colour);
  const okB = viewB ? viewB.show(fb, colour) : true;
  if (overlay) {
    const cell = comparison.cellOfA[frameA];
    const [theta, x0, z0] = comparison.alignment[cell];
    viewB.content.rotation.set(0, theta, 0);
    viewB.content.position.set(x0, 0, z0);
    hook.alignment = {cell, theta_rad: theta, x0_m: x0, z0_m: z0};
  } else if (viewB) {
    viewB.content.rotation.set(0, 0, 0);
    viewB.content.position.set(0, 0, 0);
    hook.alignment = null;
  }
  hook.frameA = frameA;
  hook.frameB = fb;
  hook.markersVisibleA = viewA.numMarkersVisible || 0;
  hook.markersVisibleB = viewB ? viewB.numMarkersVisible || 0 : 0;
  hook.ghostsVisibleA = viewA.numGhostsVisible;
  hook.ghostsVisibleB = viewB ? viewB.numGhostsVisible : 0;
  render();
  updateStatus();
  drawn = okA && okB;
  hook.ready = drawn;
  return drawn;
}

async function seek(k) {
  frameA = Math.max(0, Math.min(viewA.take.num_frames - 1, Math.round(k)));
  playTimeS = frameA / viewA.take.frame_rate_hz;
  hook.ready = false;
  const fb = frameOfB(frameA);
  await Promise.all([viewA.source.ensure(frameA), viewB ? viewB.source.ensure(fb) : null]);
  draw();
}

function sourceOf(take) {
  return new FrameSource(take, embedded ? embedded.frames[take.id] : null);
}

async function choose(value) {
  const [kind, id] = value.split(':');
  comparison = kind === 'c' ? index.comparisons[Number(id)] : null;
  const takeA = comparison ? index.takes[comparison.a] : index.takes[Number(id)];
  const takeB = comparison ? index.takes[comparison.b]
                           : kind === 'p' ? index.takes[Number(id) + 1] : null;
  if (comparison && !comparison.cellOfA) comparison.cellOfA = pathLookup(comparison.path, takeA.num_frames);
  overlay = false;
  hook.overlay = false;
  ui.overlay.checked = false;
  ui.overlaybox.style.display = comparison && comparison.alignment ? '' : 'none';
  viewA = new TakeView(takeA, index.cameras, sourceOf(takeA));
  viewB = takeB ? new TakeView(takeB, index.cameras, sourceOf(takeB)) : null;
  hook.numFrames = takeA.num_frames;
  ui.scrub.max = String(takeA.num_frames - 1);
  hook.shownA = takeA.name;
  hook.shownB = takeB ? takeB.name : null;
  ui.labelA.textContent = `A: ${takeA.name}`;
  ui.labelB.textContent = takeB ? `B: ${takeB.name}` : '';
  ui.labelB.style.display = takeB ? '' : 'none';
  ui.side.style.display = (comparison && comparison.cost_png) || takeA.skeleton ? 'flex' : 'none';
  document.getElementById('costbox').style.display = comparison && comparison.cost_png ? '' : 'none';
  ui.curvebox.style.display = takeA.skeleton ? '' : 'none';
  curve = null;
  if (takeA.skeleton) {
    ui.joint.innerHTML = '';
    takeA.skeleton.joints.forEach((j, i) => {
      const o = document.createElement('option');
      o.value = String(i);
      o.textContent = j;
      ui.joint.appendChild(o);
    });
    const knee = takeA.skeleton.joints.findIndex((j) => /knee/i.test(j));
    ui.joint.value = String(knee >= 0 ? knee : Math.min(1, takeA.skeleton.joints.length - 1));
    loadCurve(takeA, Number(ui.joint.value));
  }
  if (comparison && comparison.cost_png) {
    ui.cost.src = comparison.cost_png;
    ui.costinfo.textContent = `${comparison.name}: path of ${comparison.path.length} cells`;
  }
  layout();
  await seek(0);
  frameSubject(viewA);
  ui.labelB.style.left = `${views.clientWidth / 2 + 6}px`;
  ui.labelA.style.left = '6px';
  ui.labelB.style.top = '6px';
  draw();
}

// Points the orbit at the subject of the shown frame (its joints, else its markers), from 6 m away.
function frameSubject(view) {
  const points = view.jointPositions.filter((p) => p);
  if (!points.length) for (const m of view.markers) if (m.visible) points.push(m.position);
  if (!points.length) return;
  const centre = new THREE.Vector3();
  for (const p of points) centre.add(p);
  centre.divideScalar(points.length);
  controls.target.set(centre.x, 0.9, centre.z);
  camera.position.set(centre.x + 3.5, 2.2, centre.z + 4.5);
  controls.update();
}

// The URL's fragment names what is shown, so that a page can be linked to a take or a comparison (the
// pipeline's report does): #take=<take name> or #compare=<comparison name> (its folder under compare/).
function pickOfHash(hash) {
  const m = /^#(take|compare)=(.+)$/.exec(hash);
  if (!m) return null;
  const name = decodeURIComponent(m[2]);
  const list = m[1] === 'take' ? index.takes : index.comparisons;
  const found = list.find((x) => x.name === name);
  if (!found) {
    hook.errors.push(`${hash}: no ${m[1]} of that name`);
    return null;
  }
  return `${m[1] === 'take' ? 't' : 'c'}:${found.id}`;
}

function hashOfPick(value) {
  const [kind, id] = value.split(':');
  if (kind === 't') return `#take=${encodeURIComponent(index.takes[Number(id)].name)}`;
  if (kind === 'c') return `#compare=${encodeURIComponent(index.comparisons[Number(id)].name)}`;
  return '';
}

function fillPicker() {
  ui.pick.innerHTML = '';
  const add = (value, text) => {
    const o = document.createElement('option');
    o.value = value;
    o.textContent = text;
    ui.pick.appendChild(o);
  };
  index.comparisons.forEach((c) => add(`c:${c.id}`, `compare ${c.name}`));
  index.takes.forEach((t) => add(`t:${t.id}`, `take ${t.name} (${t.num_frames} frames)`));
  for (let i = 0; i + 1 < index.takes.length; ++i)
    add(`p:${i}`, `${index.takes[i].name} | ${index.takes[i + 1].name} (same time)`);
  if (!index.comparisons.length && index.takes.length >= 2) ui.pick.value = 'p:0';
  const fromUrl = pickOfHash(location.hash);
  if (fromUrl) ui.pick.value = fromUrl;
  for (const c of index.cameras) {
    const o = document.createElement('option');
    o.value = c.name;
    o.textContent = `from ${c.name}`;
    ui.viewfrom.appendChild(o);
  }
  ui.viewfrom.style.display = index.cameras.length ? '' : 'none';
}

let lastTick = null;
const drawTimes = [];
function tick(now) {
  requestAnimationFrame(tick);
  if (!viewA) return;
  const dt = lastTick === null ? 0 : (now - lastTick) / 1000;
  lastTick = now;
  if (playing) {
    playTimeS += dt * Number(ui.speed.value);
    let k = Math.floor(playTimeS * viewA.take.frame_rate_hz);
    if (k >= viewA.take.num_frames) {
      if (ui.loop.checked) {
        k = 0;
        playTimeS = 0;
      } else {
        k = viewA.take.num_frames - 1;
        setPlaying(false);
      }
    }
    if (k !== frameA || !drawn) {
      frameA = k;
      viewA.source.ensure(frameA);
      if (viewB) viewB.source.ensure(frameOfB(frameA));
      if (draw()) drawTimes.push(now);
      else ++hook.waitingForData;
    }
    while (drawTimes.length && drawTimes[0] <= now - 1000) drawTimes.shift();
    hook.drawsPerSecond = drawTimes.length;
  }
  if (controls.enabled) controls.update();
}

function setPlaying(on) {
  playing = on;
  ui.play.textContent = on ? 'Pause' : 'Play';
  playTimeS = frameA / viewA.take.frame_rate_hz;
}

function bindControls() {
  ui.play.addEventListener('click', () => setPlaying(!playing));
  ui.scrub.addEventListener('input', () => seek(Number(ui.scrub.value)));
  ui.pick.addEventListener('change', () => {
    history.replaceState(null, '', hashOfPick(ui.pick.value) || location.pathname + location.search);
    choose(ui.pick.value);
  });
  ui.colour.addEventListener('change', () => draw());
  ui.frames.addEventListener('change', () => setJointFrames(ui.frames.checked));
  ui.ghosts.addEventListener('change', () => setGhosts(ui.ghosts.checked));
  ui.overlay.addEventListener('change', () => setOverlay(ui.overlay.checked));
  ui.viewfrom.addEventListener('change', () => viewFrom(index.cameras.find((c) => c.name === ui.viewfrom.value) || null));
  ui.joint.addEventListener('change', () => loadCurve(viewA.take, Number(ui.joint.value)));
  controls.addEventListener('change', () => render());
  window.addEventListener('resize', () => { layout(); render(); });
  window.addEventListener('keydown', (e) => {
    if (e.target instanceof HTMLSelectElement) return;  // Arrows pick an option there.
    if (e.code === 'Space') {
      setPlaying(!playing);
      e.preventDefault();
    } else if (e.code === 'KeyF') {
      setJointFrames(!hook.jointFrames);
    } else if (e.code === 'KeyG') {
      setGhosts(!hook.ghosts);
    } else if (e.code === 'KeyO') {
      setOverlay(!overlay);
    } else if (e.code === 'ArrowRight' || e.code === 'ArrowLeft') {
      setPlaying(false);
      seek(frameA + (e.code === 'ArrowRight' ? 1 : -1) * (e.shiftKey ? 10 : 1));
      e.preventDefault();
    }
  });
  // Marker names on hover.
  const raycaster = new THREE.Raycaster();
  renderer.domElement.addEventListener('pointermove', (e) => {
    const rect = renderer.domElement.getBoundingClientRect();
    const half = viewB && !overlay ? rect.width / 2 : rect.width;
    const inB = viewB && !overlay && e.clientX - rect.left >= half;
    const view = inB ? viewB : viewA;
    const x = ((e.clientX - rect.left - (inB ? half : 0)) / half) * 2 - 1;
    const y = -((e.clientY - rect.top) / rect.height) * 2 + 1;
    raycaster.setFromCamera(new THREE.Vector2(x, y), camera);
    const hit = raycaster.intersectObjects(view.markers.filter((m) => m.visible))[0];
    ui.hover.style.display = hit ? 'block' : 'none';
    if (hit) {
      const u = hit.object.userData;
      ui.hover.textContent = u.segment ? `${u.name} (${u.segment})` : u.name;
      ui.hover.style.left = `${e.clientX - rect.left + 12}px`;
      ui.hover.style.top = `${e.clientY - rect.top + 12}px`;
    }
  });
  ui.cost.addEventListener('load', () => updateStatus());
}

function setJointFrames(on) {
  hook.jointFrames = on;
  ui.frames.checked = on;
  for (const v of [viewA, viewB]) if (v && v.frameAxes) v.frameAxes.visible = on;
  render();
}

// The overlay: B drawn in A's view after the alignment of the shown path cell (the rotation about y by theta,
// then the floor translation (x0, z0): three.js' rotation about y is d^p's), in its own colour, without its
// floor, axes and frusta. Only for a comparison with an alignment.
function setOverlay(on) {
  overlay = !!(on && comparison && comparison.alignment && viewB);
  hook.overlay = overlay;
  ui.overlay.checked = overlay;
  if (viewB) {
    viewB.scene.background = overlay ? null : new THREE.Color(kBackground);
    for (const o of [viewB.grid, viewB.axes, viewB.cameras]) o.visible = !overlay;
    viewB.skeletonMaterial.color.set(overlay ? kSkeletonColourOverlaidB : kSkeletonColour);
  }
  ui.labelB.style.left = overlay ? '6px' : `${views.clientWidth / 2 + 6}px`;
  ui.labelB.style.top = overlay ? '30px' : '6px';
  ui.labelB.textContent = viewB ? `B${overlay ? ' (aligned, blue)' : ''}: ${viewB.take.name}` : '';
  layout();
  draw();
}

function setGhosts(on) {
  hook.ghosts = on;
  ui.ghosts.checked = on;
  draw();
}

hook.seek = (k) => seek(k);
hook.setGhosts = (on) => setGhosts(on);
hook.setOverlay = (on) => setOverlay(on);
hook.setJointFrames = (on) => setJointFrames(on);
hook.play = (on) => setPlaying(on);
hook.viewFrom = (name) => {
  ui.viewfrom.value = name || '';
  viewFrom(index.cameras.find((c) => c.name === name) || null);
};
hook.setMarkersVisible = (on) => {
  for (const v of [viewA, viewB]) if (v) v.markerGroup.visible = on;
  render();
};
hook.setCamerasVisible = (on) => {
  for (const v of [viewA, viewB]) if (v) v.cameras.visible = on;
  render();
};

async function start() {
  try {
    // The served page asks for the index in its head (apps/view_command.cc), while this bundle loads.
    index = embedded ? embedded.index : await (window.MOCAP_INDEX_REQUEST || fetchJson('/api/index'));
    hook.index = index;
    hook.indexLoadedMs = performance.now();
    hook.startTimings.index_ms = hook.indexLoadedMs;
    fillPicker();
    bindControls();
    await choose(ui.pick.value);
    hook.firstFrameMs = performance.now();
    hook.startTimings.first_frame_ms = hook.firstFrameMs;
    requestAnimationFrame(tick);
  } catch (e) {
    hook.errors.push(String(e));
    console.error(e);
  }
}

start();
