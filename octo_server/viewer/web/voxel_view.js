// The 3D view: the occupied voxels as instanced cubes coloured by height (blue low .. red high) or
// by echo intensity (purple weak .. yellow strong); these are the only saturated colours (the
// path is a white line, the metre grid on z = 0 grey). Orbit controls (three.js, bundled at build time).
import * as THREE from 'three';
import {OrbitControls} from 'three/addons/controls/OrbitControls.js';

export class VoxelView {
  constructor(canvas, note) {
    this.canvas = canvas;
    this.note = note;
    this.frames = 0;
    this.count = 0;
    this.colourBy = 'height';  // or 'intensity'
    this.voxels = new Float32Array(0);
    // preserveDrawingBuffer: the frame stays readable after it is shown (screenshots, tests).
    this.renderer = new THREE.WebGLRenderer({canvas, antialias: true, preserveDrawingBuffer: true});
    this.renderer.setPixelRatio(window.devicePixelRatio || 1);
    this.renderer.setSize(canvas.clientWidth || canvas.width, canvas.clientHeight || canvas.height, false);
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(0x20262b);
    this.camera = new THREE.PerspectiveCamera(50, (canvas.clientWidth || 4) / (canvas.clientHeight || 3), 0.05, 2000);
    this.camera.up.set(0, 0, 1);  // the map's z is up
    this.camera.position.set(-6, -8, 7);
    this.controls = new OrbitControls(this.camera, canvas);
    this.controls.addEventListener('change', () => this.render());
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x444444, 2.0));
    const sun = new THREE.DirectionalLight(0xffffff, 1.5);
    sun.position.set(3, -5, 10);
    this.scene.add(sun);
    const grid = new THREE.GridHelper(40, 40, 0x7a7a7a, 0x4a5257);
    grid.rotation.x = Math.PI / 2;  // into the xy plane
    this.scene.add(grid);
    this.mesh = null;
    this.pathLine = null;
    this.userMoved = false;  // the camera follows the growing map until the user orbits, zooms or pans
    this.controls.addEventListener('start', () => { this.userMoved = true; });
    this.render();
  }

  // voxels: Float32Array of [x, y, z, intensity] per voxel; size_m: the edge of one voxel.
  setVoxels(voxels, size_m) {
    const n = Math.floor(voxels.length / 4);
    if (!this.mesh || this.mesh.instanceMatrix.count < n || this.size_m !== size_m) {
      if (this.mesh) {
        this.scene.remove(this.mesh);
        this.mesh.geometry.dispose();
        this.mesh.material.dispose();
        this.mesh.dispose();
      }
      const capacity = Math.max(1024, 2 ** Math.ceil(Math.log2(Math.max(n, 1))));
      const geometry = new THREE.BoxGeometry(size_m * 0.92, size_m * 0.92, size_m * 0.92);
      this.mesh = new THREE.InstancedMesh(geometry, new THREE.MeshLambertMaterial(), capacity);
      this.mesh.frustumCulled = false;
      this.size_m = size_m;
      this.scene.add(this.mesh);
    }
    const m = new THREE.Matrix4();
    for (let i = 0; i < n; i++) {
      m.makeTranslation(voxels[4 * i], voxels[4 * i + 1], voxels[4 * i + 2]);
      this.mesh.setMatrixAt(i, m);
    }
    this.mesh.count = n;
    this.mesh.instanceMatrix.needsUpdate = true;
    this.count = n;
    this.voxels = voxels;
    this.recolour();
    if (!this.userMoved && n) this.frame(voxels, n);
    this.render();
  }

  // mode: 'height' or 'intensity'; recolours the voxels shown.
  setColourBy(mode) {
    if (mode !== 'height' && mode !== 'intensity') throw new Error(`no colour mode '${mode}'`);
    this.colourBy = mode;
    this.recolour();
    this.render();
  }

  // Colours every voxel by the current mode, over the range of the values shown: the z range for
  // height; the 5th..95th percentile for intensity (a few strong echoes do not wash out the rest).
  recolour() {
    const n = this.count, voxels = this.voxels, field = this.colourBy === 'height' ? 2 : 3;
    const values = new Float32Array(n);
    for (let i = 0; i < n; i++) values[i] = voxels[4 * i + field];
    const sorted = values.slice().sort();
    const lo = n ? sorted[field === 2 ? 0 : Math.floor(0.05 * (n - 1))] : 0;
    const hi = n ? sorted[field === 2 ? n - 1 : Math.ceil(0.95 * (n - 1))] : 0;
    const span = hi > lo ? hi - lo : 1;
    this.range = [lo, hi];
    const colour = new THREE.Color();
    for (let i = 0; i < n; i++) {
      const t = Math.min(1, Math.max(0, (values[i] - lo) / span));
      if (field === 2) colour.setHSL(0.66 * (1 - t), 0.85, 0.5);  // blue low .. red high
      else colour.setHSL(0.8 - 0.66 * t, 0.9, 0.35 + 0.25 * t);    // dark purple weak .. yellow strong
      this.mesh.setColorAt(i, colour);
    }
    if (this.mesh && this.mesh.instanceColor) this.mesh.instanceColor.needsUpdate = true;
    if (this.note) {
      const what = field === 2 ? `z ${lo.toFixed(2)} .. ${hi.toFixed(2)} m` : `echo intensity ${lo.toPrecision(3)} .. ${hi.toPrecision(3)}`;
      this.note.textContent = n ? `${n} occupied voxels, colour = ${what}` : 'no occupied voxels yet';
    }
  }

  // poses: [[stamp_s, x, y, z, yaw], ...]
  setPath(poses) {
    if (this.pathLine) {
      this.scene.remove(this.pathLine);
      this.pathLine.geometry.dispose();
    }
    const points = poses.map((p) => new THREE.Vector3(p[1], p[2], p[3]));
    if (points.length >= 2) {
      this.pathLine = new THREE.Line(new THREE.BufferGeometry().setFromPoints(points),
                                     new THREE.LineBasicMaterial({color: 0xf0f0f0}));
      this.scene.add(this.pathLine);
    }
    this.render();
  }

  // Points the camera at the voxels' centre from a distance that holds them all.
  frame(voxels, n) {
    const box = new THREE.Box3();
    for (let i = 0; i < n; i++) box.expandByPoint(new THREE.Vector3(voxels[4 * i], voxels[4 * i + 1], voxels[4 * i + 2]));
    const centre = box.getCenter(new THREE.Vector3()), size = box.getSize(new THREE.Vector3()).length();
    this.controls.target.copy(centre);
    this.camera.position.copy(centre).add(new THREE.Vector3(-0.5, -0.8, 0.6).multiplyScalar(Math.max(size, 2)));
    this.controls.update();
  }

  render() {
    this.renderer.render(this.scene, this.camera);
    this.frames++;
  }
}
