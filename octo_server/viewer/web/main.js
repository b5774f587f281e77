// The viewer's entry point. Live mode (served by `octo_server --http`): the server-sent events of
// GET /events announce map versions and status; each new version fetches /slice.png, /voxels.bin
// and /path.json once (never two at a time). Standalone mode (PREFIX.html): window.OMNI_EMBEDDED
// holds the map and nothing is fetched. window.omniViewer exposes the state for tests.
import {SliceView} from './slice_view.js';
import {VoxelView} from './voxel_view.js';
import {showStatus} from './status_panel.js';

const $ = (id) => document.getElementById(id);
const state = (window.omniViewer = {
  mode: window.OMNI_EMBEDDED ? 'standalone' : 'live',
  versionsSeen: [],      // versions announced by map events
  shownVersion: null,    // the map version the views show
  refreshes: 0,
  latenciesMs: [],       // map event's change time -> views drawn with that version
  statusEvents: 0,
  lastStatus: null,
  ready: false,
  error: null,
});

const slice = new SliceView($('slice'), $('cursor'));
let voxels = null;
try {
  voxels = new VoxelView($('voxels'), $('voxel-note'));
} catch (e) {
  $('voxel-note').textContent = `3D view unavailable: ${e.message}`;
  state.error = `WebGL: ${e.message}`;
}
state.slice = slice;
state.voxels = voxels;
state.setView = (cx, cy, s) => slice.setView(cx, cy, s);
$('fit').addEventListener('click', () => slice.resetFit());
$('colour-by').addEventListener('change', (e) => { if (voxels) voxels.setColourBy(e.target.value); });

function loadImage(src) {
  const image = new Image();
  image.src = src;
  return image.decode().then(() => image);
}

function bytesOfBase64(b64) {
  const text = atob(b64), out = new Uint8Array(text.length);
  for (let i = 0; i < text.length; i++) out[i] = text.charCodeAt(i);
  return out.buffer;
}

// The little-endian float32 voxel records as a Float32Array.
function floatsOf(buffer) {
  const view = new DataView(buffer), out = new Float32Array(buffer.byteLength >> 2);
  for (let i = 0; i < out.length; i++) out[i] = view.getFloat32(4 * i, true);
  return out;
}

function showFigures(figures) {
  const box = $('figures');
  if (!figures || !figures.length) return;
  const h = document.createElement('h2');
  h.textContent = 'Run figures';
  box.appendChild(h);
  for (const f of figures) {
    const img = document.createElement('img');
    img.alt = f.name;
    img.title = f.name;
    img.src = `data:image/png;base64,${f.png_base64}`;
    box.appendChild(img);
  }
}

async function standalone(d) {
  document.body.classList.add('standalone');
  document.title = `${d.title} – octo_server map`;
  $('title').textContent = d.title;
  $('connection').textContent = 'offline run';
  const s = d.slice;
  const image = await loadImage(`data:image/png;base64,${s.png_base64}`);
  if (d.truth) slice.setTruth(d.truth);
  slice.setPath(d.path.poses);
  slice.setSlice({image, originX: s.origin_x_m, originY: s.origin_y_m, resolution: s.resolution_m, width: s.width, height: s.height});
  if (voxels) {
    voxels.setVoxels(floatsOf(bytesOfBase64(d.voxels.base64)), d.voxels.resolution_m);
    voxels.setPath(d.path.poses);
  }
  showStatus($('status'), d.summary, true);
  showFigures(d.figures);
  state.ready = true;
}

// ---- live mode ----
const token = new URLSearchParams(location.hash.slice(1)).get('token');
const authHeaders = token ? {Authorization: `Bearer ${token}`} : {};

async function post(path, body) {
  const res = await fetch(path, {method: 'POST', headers: {'Content-Type': 'application/json', ...authHeaders},
                                 body: body === undefined ? '' : JSON.stringify(body)});
  const text = await res.text();
  $('action-result').textContent = `${path} → ${res.status}\n${text}`;
  if (!res.ok) throw new Error(`${path}: ${res.status} ${text}`);
  return JSON.parse(text);
}

let inFlight = false, pending = null;

// Fetches the map views once; a request for a newer version while one runs is remembered and
// served right after.
async function refresh(announced) {
  if (inFlight) {
    if (!pending || (announced && announced.version > pending.version)) pending = announced || {version: 0};
    return;
  }
  inFlight = true;
  try {
    const [sliceRes, voxelRes, pathRes] = await Promise.all(
        ['slice.png', 'voxels.bin', 'path.json'].map((p) => fetch(p, {headers: authHeaders})));
    for (const r of [sliceRes, voxelRes, pathRes]) if (!r.ok) throw new Error(`${r.url}: HTTP ${r.status}`);
    const h = sliceRes.headers;
    const url = URL.createObjectURL(await sliceRes.blob());
    const image = await loadImage(url);
    URL.revokeObjectURL(url);
    const buffer = await voxelRes.arrayBuffer();
    const path = await pathRes.json();
    slice.setPath(path.poses);
    slice.setSlice({image, originX: Number(h.get('X-Slice-Origin-X-M')), originY: Number(h.get('X-Slice-Origin-Y-M')),
                    resolution: Number(h.get('X-Slice-Resolution-M')), width: image.naturalWidth, height: image.naturalHeight});
    if (voxels) {
      voxels.setVoxels(floatsOf(buffer), Number(voxelRes.headers.get('X-Voxel-Size-M')));
      voxels.setPath(path.poses);
    }
    const version = Math.min(Number(h.get('X-Map-Version')), Number(voxelRes.headers.get('X-Map-Version')));
    state.shownVersion = version;
    state.refreshes++;
    if (announced && announced.changed_ms && version >= announced.version) state.latenciesMs.push(Date.now() - announced.changed_ms);
    $('version').textContent = `map version ${version}`;
  } catch (e) {
    console.warn(`map refresh failed: ${e.message}`);
  } finally {
    inFlight = false;
  }
  if (pending) {
    const next = pending;
    pending = null;
    refresh(next);
  }
}

function live() {
  const badge = $('connection');
  const events = new EventSource(token ? `events?token=${encodeURIComponent(token)}` : 'events');
  events.addEventListener('open', () => { badge.textContent = 'live'; badge.className = 'badge ok'; });
  events.addEventListener('error', () => { badge.textContent = 'reconnecting'; badge.className = 'badge bad'; });
  events.addEventListener('map', (e) => {
    const m = JSON.parse(e.data);
    state.versionsSeen.push(m.version);
    if (m.version !== state.shownVersion) refresh(m);
  });
  events.addEventListener('status', (e) => {
    state.statusEvents++;
    state.lastStatus = JSON.parse(e.data);
    showStatus($('status'), state.lastStatus);
  });
  const boxButton = $('box-mode');
  boxButton.addEventListener('click', () => {
    slice.boxMode = !slice.boxMode;
    boxButton.setAttribute('aria-pressed', String(slice.boxMode));
    $('slice').classList.toggle('box', slice.boxMode);
  });
  slice.onBox = (min, max) => {
    const zMin = Number($('box-z-min').value), zMax = Number($('box-z-max').value);
    post('clear_bbox', {min: [min[0], min[1], zMin], max: [max[0], max[1], zMax]}).catch((e) => console.warn(e.message));
  };
  $('save').addEventListener('click', () => {
    const prefix = $('save-prefix').value.trim();
    post('save', prefix ? {prefix} : undefined).then((r) => { state.lastSave = r; }).catch((e) => console.warn(e.message));
  });
  $('reset').addEventListener('click', () => {
    if (window.confirm('Forget the whole map?')) post('reset').catch((e) => console.warn(e.message));
  });
  refresh(null).then(() => { state.ready = true; });
}

if (state.mode === 'standalone') {
  standalone(window.OMNI_EMBEDDED).catch((e) => {
    state.error = e.message;
    console.error(`cannot show the embedded map: ${e.message}`);
  });
} else {
  live();
}
