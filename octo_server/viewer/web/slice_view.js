// The 2D slice on a canvas: the slice image placed in metres, axes in metres on both edges, the
// truth outline, the robot's path and pose; drag pans, the wheel zooms about the cursor, and in
// box mode a drag draws the box to clear.
//
// View contract (the browser test relies on it): a world point (x, y) in metres is drawn at canvas
// pixel (W / 2 + (x - cx) * s, H / 2 - (y - cy) * s), W x H the canvas size in CSS pixels,
// (cx, cy) the view centre and s the scale in pixels per metre.

const NICE_STEPS_M = [0.05, 0.1, 0.2, 0.5, 1, 2, 5, 10, 20, 50, 100, 200, 500];

export class SliceView {
  constructor(canvas, cursorLabel) {
    this.canvas = canvas;
    this.ctx = canvas.getContext('2d');
    this.cursorLabel = cursorLabel;
    this.view = {cx: 0, cy: 0, s: 40};
    this.userMoved = false;
    this.slice = null;  // {image, originX, originY, resolution, width, height}
    this.poses = [];
    this.truth = null;
    this.boxMode = false;
    this.onBox = null;  // (min [x, y], max [x, y]) => void
    this.drag = null;
    this.draws = 0;
    this.attachInput();
  }

  get width() { return this.canvas.clientWidth || this.canvas.width; }
  get height() { return this.canvas.clientHeight || this.canvas.height; }

  toCanvas(x, y) {
    const v = this.view;
    return [this.width / 2 + (x - v.cx) * v.s, this.height / 2 - (y - v.cy) * v.s];
  }
  toWorld(px, py) {
    const v = this.view;
    return [v.cx + (px - this.width / 2) / v.s, v.cy - (py - this.height / 2) / v.s];
  }

  setSlice(slice) {
    this.slice = slice;
    if (!this.userMoved) this.fit();
    this.draw();
  }
  setPath(poses) { this.poses = poses; this.draw(); }
  setTruth(objects) { this.truth = objects; this.draw(); }
  setView(cx, cy, s) { this.view = {cx, cy, s}; this.userMoved = true; this.draw(); }

  // The extent of everything drawn: [xmin, ymin, xmax, ymax], or null.
  extent() {
    let e = null;
    const grow = (x, y) => {
      if (!e) e = [x, y, x, y];
      else e = [Math.min(e[0], x), Math.min(e[1], y), Math.max(e[2], x), Math.max(e[3], y)];
    };
    const s = this.slice;
    if (s && s.width * s.height > 1) {
      grow(s.originX, s.originY);
      grow(s.originX + s.width * s.resolution, s.originY + s.height * s.resolution);
    }
    for (const p of this.poses) grow(p[1], p[2]);
    return e;
  }

  fit() {
    const e = this.extent();
    if (!e) return;
    const w = Math.max(e[2] - e[0], 1), h = Math.max(e[3] - e[1], 1);
    const s = Math.min((this.width - 60) / w, (this.height - 40) / h);
    this.view = {cx: (e[0] + e[2]) / 2, cy: (e[1] + e[3]) / 2, s: Math.max(s, 1)};
    this.draw();
  }

  resetFit() { this.userMoved = false; this.fit(); }

  draw() {
    const c = this.canvas, ctx = this.ctx, dpr = window.devicePixelRatio || 1;
    const W = this.width, H = this.height;
    if (c.width !== Math.round(W * dpr) || c.height !== Math.round(H * dpr)) {
      c.width = Math.round(W * dpr);
      c.height = Math.round(H * dpr);
    }
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx.fillStyle = '#cdcdcd';  // unknown, as map_server draws it
    ctx.fillRect(0, 0, W, H);
    const s = this.slice;
    if (s) {
      const [x0, y0] = this.toCanvas(s.originX, s.originY + s.height * s.resolution);
      ctx.imageSmoothingEnabled = false;
      ctx.drawImage(s.image, x0, y0, s.width * s.resolution * this.view.s, s.height * s.resolution * this.view.s);
    }
    this.drawTruth();
    this.drawPath();
    this.drawBox();
    this.drawAxes();
    this.draws++;
  }

  drawTruth() {
    if (!this.truth) return;
    const ctx = this.ctx;
    ctx.save();
    ctx.strokeStyle = '#1f77b4';
    ctx.lineWidth = 1;
    ctx.setLineDash([4, 3]);
    for (const o of this.truth) {
      ctx.beginPath();
      if (o.kind === 'wall') {
        ctx.moveTo(...this.toCanvas(o.a_xy[0], o.a_xy[1]));
        ctx.lineTo(...this.toCanvas(o.b_xy[0], o.b_xy[1]));
      } else {
        const [px, py] = this.toCanvas(o.center_xy[0], o.center_xy[1]);
        ctx.arc(px, py, Math.max(o.radius_m * this.view.s, 2), 0, 2 * Math.PI);
      }
      ctx.stroke();
    }
    ctx.restore();
  }

  drawPath() {
    const p = this.poses, ctx = this.ctx;
    if (!p.length) return;
    ctx.save();
    ctx.strokeStyle = '#ff7f0e';
    ctx.lineWidth = 2;
    ctx.beginPath();
    p.forEach((q, i) => (i ? ctx.lineTo : ctx.moveTo).apply(ctx, this.toCanvas(q[1], q[2])));
    ctx.stroke();
    // The robot: a triangle pointing along its heading.
    const last = p[p.length - 1];
    const [px, py] = this.toCanvas(last[1], last[2]);
    ctx.translate(px, py);
    ctx.rotate(-last[4]);
    ctx.fillStyle = '#d32f2f';
    ctx.beginPath();
    ctx.moveTo(12, 0);
    ctx.lineTo(-7, 7);
    ctx.lineTo(-7, -7);
    ctx.closePath();
    ctx.fill();
    ctx.restore();
  }

  drawBox() {
    if (!this.drag || this.drag.kind !== 'box') return;
    const d = this.drag, ctx = this.ctx;
    ctx.save();
    ctx.strokeStyle = '#e65100';
    ctx.fillStyle = 'rgba(255, 152, 0, 0.2)';
    ctx.setLineDash([5, 3]);
    const x = Math.min(d.x0, d.x1), y = Math.min(d.y0, d.y1), w = Math.abs(d.x1 - d.x0), h = Math.abs(d.y1 - d.y0);
    ctx.fillRect(x, y, w, h);
    ctx.strokeRect(x, y, w, h);
    ctx.restore();
  }

  drawAxes() {
    const ctx = this.ctx, W = this.width, H = this.height, s = this.view.s;
    const step = NICE_STEPS_M.find((m) => m * s >= 60) || NICE_STEPS_M[NICE_STEPS_M.length - 1];
    const digits = step < 0.1 ? 2 : step < 1 ? 1 : 0;
    const [wx0, wy1] = this.toWorld(0, 0), [wx1, wy0] = this.toWorld(W, H);
    ctx.save();
    ctx.strokeStyle = 'rgba(0, 0, 0, 0.12)';
    ctx.lineWidth = 1;
    ctx.font = '11px sans-serif';
    ctx.fillStyle = 'rgba(255, 255, 255, 0.8)';
    ctx.fillRect(0, H - 16, W, 16);
    ctx.fillRect(0, 0, 40, H - 16);
    ctx.fillStyle = '#333';
    ctx.textAlign = 'center';
    for (let x = Math.ceil(wx0 / step) * step; x <= wx1; x += step) {
      const [px] = this.toCanvas(x, 0);
      if (px < 40) continue;
      ctx.beginPath(); ctx.moveTo(px, 0); ctx.lineTo(px, H - 16); ctx.stroke();
      ctx.fillText(x.toFixed(digits), px, H - 4);
    }
    ctx.textAlign = 'right';
    for (let y = Math.ceil(wy0 / step) * step; y <= wy1; y += step) {
      const [, py] = this.toCanvas(0, y);
      if (py > H - 16) continue;
      ctx.beginPath(); ctx.moveTo(40, py); ctx.lineTo(W, py); ctx.stroke();
      ctx.fillText(y.toFixed(digits), 36, py + 4);
    }
    ctx.textAlign = 'left';
    ctx.fillText('x [m]', W - 34, H - 20);
    ctx.save();
    ctx.translate(52, 14);
    ctx.fillText('y [m]', 0, 0);
    ctx.restore();
    ctx.restore();
  }

  attachInput() {
    const c = this.canvas;
    const at = (e) => {
      const r = c.getBoundingClientRect();
      return [e.clientX - r.left, e.clientY - r.top];
    };
    c.addEventListener('pointerdown', (e) => {
      const [x, y] = at(e);
      c.setPointerCapture(e.pointerId);
      this.drag = this.boxMode ? {kind: 'box', x0: x, y0: y, x1: x, y1: y} : {kind: 'pan', x, y, view: {...this.view}};
    });
    c.addEventListener('pointermove', (e) => {
      const [x, y] = at(e);
      const [wx, wy] = this.toWorld(x, y);
      if (this.cursorLabel) this.cursorLabel.textContent = `x ${wx.toFixed(2)} m, y ${wy.toFixed(2)} m`;
      if (!this.drag) return;
      if (this.drag.kind === 'pan') {
        const d = this.drag;
        this.view = {cx: d.view.cx - (x - d.x) / d.view.s, cy: d.view.cy + (y - d.y) / d.view.s, s: d.view.s};
        this.userMoved = true;
      } else {
        this.drag.x1 = x;
        this.drag.y1 = y;
      }
      this.draw();
    });
    c.addEventListener('pointerup', () => {
      const d = this.drag;
      this.drag = null;
      if (d && d.kind === 'box' && this.onBox && (d.x0 !== d.x1 || d.y0 !== d.y1)) {
        const [ax, ay] = this.toWorld(d.x0, d.y0), [bx, by] = this.toWorld(d.x1, d.y1);
        this.onBox([Math.min(ax, bx), Math.min(ay, by)], [Math.max(ax, bx), Math.max(ay, by)]);
      }
      this.draw();
    });
    c.addEventListener('wheel', (e) => {
      e.preventDefault();
      const [x, y] = at(e);
      const [wx, wy] = this.toWorld(x, y);
      const s = Math.min(Math.max(this.view.s * Math.exp(-e.deltaY * 0.0015), 0.5), 2000);
      // Keep the point under the cursor where it is.
      this.view = {cx: wx - (x - this.width / 2) / s, cy: wy + (y - this.height / 2) / s, s};
      this.userMoved = true;
      this.draw();
    }, {passive: false});
  }
}
