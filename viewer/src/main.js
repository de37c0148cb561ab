// The page of `tethys view` (docs/viewer.md): a run's geometry (geometry.bin, packed by the view
// command into the page) in 3-D with three.js. Everything it needs is in the page: no network.
//
// Frames: positions are in the local orbital frame (x radial, y along track, z orbit normal) from
// the system's centre of mass, in metres. A tether's points come as its root, its tip and each
// point's offset from the chord between them, so that small deflections keep their digits in
// 32-bit floats; the transverse exaggeration scales the part of the offset across the chord.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

function decodeBase64(text) {
  const bin = atob(text);
  const bytes = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; ++i) bytes[i] = bin.charCodeAt(i);
  return bytes.buffer;
}

function loadData() {
  const meta = JSON.parse(document.getElementById('tethys-meta').textContent);
  const times = new Float64Array(decodeBase64(document.getElementById('tethys-times').textContent));
  const frames = new Float32Array(decodeBase64(document.getElementById('tethys-frames').textContent));
  return { meta, times, frames };
}

// A colour per name (the same name, the same colour, in every run).
function nameColor(name) {
  let h = 2166136261;
  for (let i = 0; i < name.length; ++i) h = Math.imul(h ^ name.charCodeAt(i), 16777619);
  return new THREE.Color().setHSL(((h >>> 0) % 360) / 360, 0.55, 0.6);
}

// Tension colour map (viridis, 5 stops) on [0, 1].
const kViridis = [[0.267, 0.005, 0.329], [0.229, 0.322, 0.546], [0.128, 0.567, 0.551],
                  [0.369, 0.789, 0.383], [0.993, 0.906, 0.144]];
function viridis(u, out) {
  const x = Math.min(Math.max(u, 0), 1) * (kViridis.length - 1);
  const i = Math.min(Math.floor(x), kViridis.length - 2), f = x - i;
  const a = kViridis[i], b = kViridis[i + 1];
  out[0] = a[0] + f * (b[0] - a[0]);
  out[1] = a[1] + f * (b[1] - a[1]);
  out[2] = a[2] + f * (b[2] - a[2]);
}
const kSlackColor = [1.0, 0.25, 0.85];

function formatNumber(x, digits = 4) {
  if (!isFinite(x)) return String(x);
  const a = Math.abs(x);
  if (a !== 0 && (a >= 1e6 || a < 1e-3)) return x.toExponential(digits - 1);
  return x.toPrecision(digits);
}

class Viewer {
  constructor(data) {
    this.meta = data.meta;
    this.times = data.times;
    this.frames = data.frames;
    this.count = this.times.length;
    this.stride = this.meta.frame_floats;
    this.frame = 0;
    this.playing = false;
    this.exaggeration = 1;
    this.simSpeed = this.meta.default_speed;  // simulated seconds per second
    this.playedFrames = 0;  // frames drawn while playing (measureFps)
    this.initRenderer();
    this.initScene();
    this.initInset();
    this.initControls();
    this.setCamera('follow');
    this.setFrame(0);
  }

  initRenderer() {
    const canvas = document.getElementById('view');
    this.renderer = new THREE.WebGLRenderer({ canvas, antialias: false, powerPreference: "high-performance" });
    this.renderer.setPixelRatio(1);
    this.renderer.autoClear = false;
    this.resize();
    window.addEventListener('resize', () => { this.resize(); this.draw(); });
  }

  resize() {
    const w = window.innerWidth, h = window.innerHeight;
    this.renderer.setSize(w, h, false);
    this.width = w;
    this.height = h;
    if (this.camera) {
      this.camera.aspect = w / h;
      this.camera.updateProjectionMatrix();
    }
  }

  initScene() {
    const m = this.meta;
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(0x10131a);
    this.scene.add(new THREE.AmbientLight(0xffffff, 0.55));
    const sun = new THREE.DirectionalLight(0xffffff, 1.6);
    sun.position.set(1, -0.6, 0.8);
    this.scene.add(sun);
    const extent = m.extent_m;
    this.camera = new THREE.PerspectiveCamera(40, this.width / this.height, extent * 1e-3,
                                              extent * 100);
    this.camera.up.set(1, 0, 0);  // radial up: the chain hangs along the local vertical
    // Bodies: one instanced unit box, each instance scaled to its inertia box (times the body
    // scale: at the chain's scale a 30 m station would be a dot).
    const nb = m.bodies.length;
    const box = new THREE.BoxGeometry(1, 1, 1);
    this.bodyMesh = new THREE.InstancedMesh(box, new THREE.MeshLambertMaterial(), Math.max(nb, 1));
    this.bodyMesh.count = nb;
    this.bodyMesh.frustumCulled = false;
    const largest = Math.max(1e-9, ...m.bodies.map((b) => Math.max(...b.box_m)));
    this.largestBody = largest;
    this.bodySizes = m.bodies.map((b) => {
      const s = b.box_m.map((x) => Math.max(x, 0.05 * largest));  // (a point mass: a small box)
      return new THREE.Vector3(s[0], s[1], s[2]);
    });
    this.boxQuats = m.bodies.map((b) => new THREE.Quaternion(b.box_quat_body[1], b.box_quat_body[2],
                                                               b.box_quat_body[3], b.box_quat_body[0]));
    this.cmBody = m.bodies.map((b) => new THREE.Vector3(...b.center_of_mass_body_m));
    m.bodies.forEach((b, i) => this.bodyMesh.setColorAt(i, nameColor(b.name)));
    if (this.bodyMesh.instanceColor) this.bodyMesh.instanceColor.needsUpdate = true;
    this.scene.add(this.bodyMesh);
    this.initTethers();
    // The orbital frame's axes at the centre of mass (unit arrows, scaled with the chain).
    const axes = [[1, 0, 0, 0xe05050, 'radial'], [0, 1, 0, 0x50c050, 'along track'],
                  [0, 0, 1, 0x5080ff, 'orbit normal']];
    this.axesGroup = new THREE.Group();
    this.axisLabels = [];
    for (const [x, y, z, color, label] of axes) {
      const dir = new THREE.Vector3(x, y, z);
      this.axesGroup.add(new THREE.ArrowHelper(dir, new THREE.Vector3(), 1, color, 0.08, 0.04));
      const el = document.createElement('div');
      el.className = 'axis-label';
      el.textContent = label;
      el.style.color = '#' + color.toString(16).padStart(6, '0');
      document.body.appendChild(el);
      this.axisLabels.push({ el, point: dir.multiplyScalar(1.08) });
    }
    this.scene.add(this.axesGroup);
  }

  initTethers() {
    const m = this.meta;
    const nt = m.tethers.length, np = m.points;
    this.tubes = nt <= m.tube_limit;  // level of detail: lines for long chains
    const radial = this.tubes ? 8 : 1;
    const verts = nt * np * radial;
    this.tetherPositions = new Float32Array(Math.max(verts, 1) * 3);
    this.tetherColors = new Float32Array(Math.max(verts, 1) * 3);
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.BufferAttribute(this.tetherPositions, 3));
    geometry.setAttribute('color', new THREE.BufferAttribute(this.tetherColors, 3));
    const index = [];
    for (let t = 0; t < nt; ++t) {
      const base = t * np * radial;
      for (let i = 0; i + 1 < np; ++i) {
        if (!this.tubes) {
          index.push(base + i, base + i + 1);
          continue;
        }
        for (let r = 0; r < radial; ++r) {
          const a = base + i * radial + r, b = base + i * radial + ((r + 1) % radial);
          const c = a + radial, d = b + radial;
          index.push(a, c, b, b, c, d);
        }
      }
    }
    geometry.setIndex(index);
    geometry.attributes.position.setUsage(THREE.DynamicDrawUsage);
    geometry.attributes.color.setUsage(THREE.DynamicDrawUsage);
    this.tetherGeometry = geometry;
    if (this.tubes) {
      this.tetherObject = new THREE.Mesh(geometry, new THREE.MeshLambertMaterial({
        vertexColors: true, side: THREE.DoubleSide }));
    } else {
      this.tetherObject = new THREE.LineSegments(geometry, new THREE.LineBasicMaterial({
        vertexColors: true }));
    }
    this.tetherObject.frustumCulled = false;
    this.scene.add(this.tetherObject);
    this.radial = radial;
  }

  initInset() {
    const m = this.meta;
    this.insetScene = new THREE.Scene();
    this.insetScene.add(new THREE.AmbientLight(0xffffff, 0.7));
    const light = new THREE.DirectionalLight(0xffffff, 1.2);
    light.position.set(1, 1, 1);
    this.insetScene.add(light);
    const R = m.earth_radius_m;
    this.insetScene.add(new THREE.Mesh(new THREE.SphereGeometry(1, 32, 16),
                                       new THREE.MeshLambertMaterial({ color: 0x2a5db0 })));
    const track = new Float32Array(this.count * 3);
    let maxR = 1;
    for (let f = 0; f < this.count; ++f) {
      const o = f * this.stride + m.offsets.cm_eci;
      for (let i = 0; i < 3; ++i) track[3 * f + i] = this.frames[o + i] / R;
      maxR = Math.max(maxR, Math.hypot(track[3 * f], track[3 * f + 1], track[3 * f + 2]));
    }
    const tg = new THREE.BufferGeometry();
    tg.setAttribute('position', new THREE.BufferAttribute(track, 3));
    this.insetScene.add(new THREE.Line(tg, new THREE.LineBasicMaterial({ color: 0xffd060 })));
    this.insetMarker = new THREE.Mesh(new THREE.SphereGeometry(0.06 * maxR, 12, 8),
                                      new THREE.MeshBasicMaterial({ color: 0xff4040 }));
    this.insetScene.add(this.insetMarker);
    // Looking down the orbit normal (ECI) of the first frame.
    const q = this.frameQuat(0);
    const normal = new THREE.Vector3(0, 0, 1).applyQuaternion(q);
    this.insetCamera = new THREE.OrthographicCamera(-1.3 * maxR, 1.3 * maxR, 1.3 * maxR,
                                                    -1.3 * maxR, 0.01, 100 * maxR);
    this.insetCamera.position.copy(normal.multiplyScalar(10 * maxR));
    this.insetCamera.lookAt(0, 0, 0);
  }

  frameQuat(f) {
    const o = f * this.stride + this.meta.offsets.frame_quat_eci;
    const a = this.frames;
    return new THREE.Quaternion(a[o + 1], a[o + 2], a[o + 3], a[o]).normalize();
  }

  initControls() {
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.addEventListener('change', () => {
      if (this.following) return;
      // A zoom by the user while following sets the distance kept from then on.
      if (this.preset === 'follow')
        this.followScale = this.camera.position.distanceTo(this.controls.target) /
                           this.chainBox(this.frame).size;
      this.draw();
    });
    const slider = document.getElementById('time');
    slider.max = String(this.count - 1);
    slider.addEventListener('input', () => { this.pause(); this.setFrame(Number(slider.value)); });
    document.getElementById('play').addEventListener('click', () => this.toggle());
    const speed = document.getElementById('speed');
    for (const s of this.meta.speeds) {
      const o = document.createElement('option');
      o.value = String(s);
      o.textContent = formatNumber(s, 3) + ' s/s';
      if (s === this.simSpeed) o.selected = true;
      speed.appendChild(o);
    }
    speed.addEventListener('change', () => { this.simSpeed = Number(speed.value); });
    for (const b of document.querySelectorAll('[data-camera]'))
      b.addEventListener('click', () => this.setCamera(b.dataset.camera));
    const exag = document.getElementById('exaggeration');
    exag.addEventListener('change', () => { this.exaggeration = Number(exag.value); this.setFrame(this.frame); });
    document.addEventListener('keydown', (e) => {
      if (e.key === ' ') { this.toggle(); e.preventDefault(); }
      if (e.key === 'ArrowRight') this.setFrame(Math.min(this.frame + 1, this.count - 1));
      if (e.key === 'ArrowLeft') this.setFrame(Math.max(this.frame - 1, 0));
    });
  }

  // The chain's bounding box at frame f (orbital axes, from the centre of mass): its middle and
  // its diagonal [m].
  chainBox(f) {
    const m = this.meta, a = this.frames, base = f * this.stride, off = m.offsets;
    const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
    const bound = (o) => {
      for (let c = 0; c < 3; ++c) { lo[c] = Math.min(lo[c], a[o + c]); hi[c] = Math.max(hi[c], a[o + c]); }
    };
    for (let b = 0; b < m.bodies.length; ++b) bound(base + off.body_position + 3 * b);
    for (let t = 0; t < m.tethers.length; ++t) {
      bound(base + off.tether_root + 3 * t);
      bound(base + off.tether_tip + 3 * t);
    }
    const center = new THREE.Vector3((lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2);
    // (at least three times the largest body: a lone body, or a chain still folded up)
    const size = Math.max(Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]),
                          3 * this.largestBody, 1e-3 * m.extent_m, 1e-6);
    return { center, size };
  }

  // The drawn sizes at frame f (glyphs, not to scale): the largest body at least a part of the
  // chain's current size but no more than half the bodies' spacing along it, the tubes' radius a
  // part of it; the HUD says by how much the bodies are enlarged.
  glyphSizes(size) {
    const m = this.meta, nb = m.bodies.length;
    const drawn = Math.min(m.body_size_fraction * size, (0.5 * size) / Math.max(nb - 1, 1));
    this.bodyScale = Math.max(1, drawn / this.largestBody);
    this.tubeRadius = m.tube_radius_fraction * size;
  }

  // Camera presets: `follow` keeps the chain's middle in view from above and behind, `normal`
  // looks down the orbit normal (the orbit plane in view), `track` looks along the velocity.
  setCamera(preset) {
    const box = this.chainBox(this.frame);
    const d = (0.65 * box.size) / Math.tan((this.camera.fov * Math.PI) / 360);
    const c = this.camera, target = box.center;
    this.preset = preset;
    this.followScale = d / box.size;
    if (preset === 'normal') c.position.set(0, 0, d);
    else if (preset === 'track') c.position.set(0, -d, 0);
    else c.position.set(0.35 * d, -0.7 * d, 0.62 * d);
    c.position.add(target);
    c.up.set(1, 0, 0);
    c.lookAt(target);
    this.controls.target.copy(target);
    this.controls.update();
    this.draw();
  }

  // Following: the camera moves with the chain's middle, keeping its direction from it and its
  // distance in proportion to the chain's size (a deploying tether stays in view).
  follow(box) {
    if (this.preset !== 'follow') return;
    const offset = this.camera.position.clone().sub(this.controls.target);
    offset.setLength(this.followScale * box.size);
    this.camera.position.copy(box.center).add(offset);
    this.controls.target.copy(box.center);
    this.following = true;  // (setFrame draws once)
    this.controls.update();
    this.following = false;
  }

  toggle() { this.playing ? this.pause() : this.play(); }
  play() {
    if (this.frame >= this.count - 1) this.setFrame(0);
    this.playing = true;
    this.simTime = this.times[this.frame];
    this.last = performance.now();
    document.getElementById('play').textContent = 'pause';
    requestAnimationFrame((t) => this.tick(t));
  }
  pause() {
    this.playing = false;
    document.getElementById('play').textContent = 'play';
  }
  tick(now) {
    if (!this.playing) return;
    const dt = Math.min((now - this.last) / 1000, 0.25);
    this.last = now;
    this.simTime += dt * this.simSpeed;
    let f = this.frame;
    while (f + 1 < this.count && this.times[f + 1] <= this.simTime) ++f;
    if (f >= this.count - 1 && this.simTime >= this.times[this.count - 1] && this.loop) {
      f = 0;
      this.simTime = this.times[0];
    } else if (f >= this.count - 1 && this.simTime >= this.times[this.count - 1]) {
      this.setFrame(this.count - 1);
      this.pause();
      return;
    }
    this.setFrame(f);
    ++this.playedFrames;
    requestAnimationFrame((t) => this.tick(t));
  }

  // Fills the bodies' instance matrices and the tethers' vertices for frame f.
  setFrame(f) {
    this.frame = f;
    const m = this.meta, a = this.frames, base = f * this.stride, off = m.offsets;
    const mat = new THREE.Matrix4(), q = new THREE.Quaternion(), p = new THREE.Vector3();
    const cm = new THREE.Vector3(), scaled = new THREE.Vector3();
    const box = this.chainBox(f);  // (once per frame: the glyphs and the following camera)
    const size = box.size;
    this.glyphSizes(size);
    this.axesGroup.scale.setScalar(0.15 * size);
    for (let b = 0; b < m.bodies.length; ++b) {
      const o = base + off.body_position + 3 * b, oq = base + off.body_quat + 4 * b;
      q.set(a[oq + 1], a[oq + 2], a[oq + 3], a[oq]).normalize();
      p.set(a[o], a[o + 1], a[o + 2]);
      const qb = q.clone().multiply(this.boxQuats[b]);
      mat.compose(p, qb, scaled.copy(this.bodySizes[b]).multiplyScalar(this.bodyScale));
      this.bodyMesh.setMatrixAt(b, mat);
    }
    this.bodyMesh.instanceMatrix.needsUpdate = true;
    this.fillTethers(base);
    // The inset's marker.
    const oc = base + off.cm_eci;
    cm.set(a[oc], a[oc + 1], a[oc + 2]).divideScalar(m.earth_radius_m);
    this.insetMarker.position.copy(cm);
    document.getElementById('time').value = String(f);
    if (this.controls) this.follow(box);
    this.updateHud(base);
    this.draw();
  }

  fillTethers(base) {
    const m = this.meta, a = this.frames, off = m.offsets, np = m.points, R = this.radial;
    const root = new THREE.Vector3(), tip = new THREE.Vector3(), chord = new THREE.Vector3();
    const d = new THREE.Vector3(), pt = new THREE.Vector3(), prev = new THREE.Vector3();
    const n1 = new THREE.Vector3(), n2 = new THREE.Vector3(), tangent = new THREE.Vector3();
    const col = [0, 0, 0], pts = [];
    for (let i = 0; i < np; ++i) pts.push(new THREE.Vector3());
    const span = Math.max(m.tension_range[1] - m.tension_range[0], 1e-30);
    for (let t = 0; t < m.tethers.length; ++t) {
      const or = base + off.tether_root + 3 * t, ot = base + off.tether_tip + 3 * t;
      root.set(a[or], a[or + 1], a[or + 2]);
      tip.set(a[ot], a[ot + 1], a[ot + 2]);
      chord.subVectors(tip, root);
      const len2 = Math.max(chord.lengthSq(), 1e-30);
      const slack = a[base + off.slack + t] > 0.5;
      for (let i = 0; i < np; ++i) {
        const od = base + off.tether_offset + 3 * (t * np + i);
        d.set(a[od], a[od + 1], a[od + 2]);
        // The offset across the chord is exaggerated; along it, kept.
        const along = d.dot(chord) / len2;
        pt.copy(chord).multiplyScalar(along);
        d.sub(pt).multiplyScalar(this.exaggeration).add(pt);
        pts[i].copy(root).addScaledVector(chord, m.xi[i]).add(d);
      }
      for (let i = 0; i < np; ++i) {
        const tension = a[base + off.tension + t * np + i];
        if (slack || tension <= 0) col.splice(0, 3, ...kSlackColor);
        else viridis((tension - m.tension_range[0]) / span, col);
        if (R === 1) {
          const v = 3 * (t * np + i);
          this.tetherPositions.set([pts[i].x, pts[i].y, pts[i].z], v);
          this.tetherColors.set(col, v);
          continue;
        }
        // A ring around the tangent at point i.
        tangent.subVectors(pts[Math.min(i + 1, np - 1)], pts[Math.max(i - 1, 0)]).normalize();
        prev.set(Math.abs(tangent.x) < 0.9 ? 1 : 0, Math.abs(tangent.x) < 0.9 ? 0 : 1, 0);
        n1.crossVectors(tangent, prev).normalize();
        n2.crossVectors(tangent, n1);
        for (let r = 0; r < R; ++r) {
          const ang = (2 * Math.PI * r) / R;
          const v = 3 * ((t * np + i) * R + r);
          const cx = Math.cos(ang) * this.tubeRadius, sy = Math.sin(ang) * this.tubeRadius;
          this.tetherPositions[v] = pts[i].x + cx * n1.x + sy * n2.x;
          this.tetherPositions[v + 1] = pts[i].y + cx * n1.y + sy * n2.y;
          this.tetherPositions[v + 2] = pts[i].z + cx * n1.z + sy * n2.z;
          this.tetherColors.set(col, v);
        }
      }
    }
    this.tetherGeometry.attributes.position.needsUpdate = true;
    this.tetherGeometry.attributes.color.needsUpdate = true;
    if (this.tubes) this.tetherGeometry.computeVertexNormals();
  }

  updateHud(base) {
    const m = this.meta, a = this.frames, off = m.offsets, np = m.points;
    const t = this.times[this.frame];
    const lines = [`t = ${formatNumber(t, 6)} s (${formatNumber(t / m.period_s, 4)} orbits)` +
                   `   frame ${this.frame + 1} / ${this.count}`];
    const slack = [];
    let total = 0, tmax = -Infinity;
    m.tethers.forEach((tt, k) => {
      const l = a[base + off.length + k];
      let tk = -Infinity;
      for (let i = 0; i < np; ++i) tk = Math.max(tk, a[base + off.tension + k * np + i]);
      total += l;
      tmax = Math.max(tmax, tk);
      if (a[base + off.slack + k] > 0.5) slack.push(tt.name);
      if (m.tethers.length <= 6) {
        const ang = base + off.angles + 3 * k;
        lines.push(`${tt.name}: length ${formatNumber(l, 6)} m, tension max ${formatNumber(tk)} N, ` +
                   `${a[ang].toFixed(1)}° from vertical (in plane ${a[ang + 1].toFixed(1)}°, ` +
                   `out of plane ${a[ang + 2].toFixed(1)}°)`);
      }
    });
    if (m.tethers.length > 6)
      lines.push(`${m.tethers.length} tethers: total length ${formatNumber(total, 6)} m, ` +
                 `largest tension ${formatNumber(tmax)} N`);
    lines.push(slack.length ? `slack: ${slack.slice(0, 8).join(', ')}${slack.length > 8 ? ' ...' : ''}`
                            : 'no tether slack');
    document.getElementById('readout').textContent = lines.join('\n');
    document.getElementById('scales').textContent =
        `bodies ×${formatNumber(this.bodyScale, 3)} (boxes of their inertia)   ` +
        `transverse deflection ×${this.exaggeration}   ` +
        (this.tubes ? 'tethers as tubes (radius not to scale)' : `tethers as lines (${m.tethers.length} tethers)`);
  }

  draw() {
    if (!this.renderer) return;
    const r = this.renderer;
    r.setScissorTest(false);
    r.setViewport(0, 0, this.width, this.height);
    r.clear();
    r.render(this.scene, this.camera);
    const s = Math.min(220, Math.floor(0.3 * Math.min(this.width, this.height)));
    r.setScissorTest(true);
    r.setScissor(this.width - s - 10, 10, s, s);
    r.setViewport(this.width - s - 10, 10, s, s);
    r.setClearColor(0x000000, 1);
    r.clear();
    r.render(this.insetScene, this.insetCamera);
    r.setScissorTest(false);
    r.setClearColor(0x000000, 0);
    const v = new THREE.Vector3();
    for (const { el, point } of this.axisLabels) {
      v.copy(point).multiplyScalar(this.axesGroup.scale.x).project(this.camera);
      el.style.display = v.z < 1 ? '' : 'none';
      el.style.left = `${((v.x + 1) / 2) * this.width}px`;
      el.style.top = `${((1 - v.y) / 2) * this.height}px`;
    }
  }

  // For tests and scripts (docs/viewer.md): the camera's matrices (column-major, as three.js
  // stores them) and a frame rate measured over `seconds` of playing.
  cameraMatrices() {
    this.camera.updateMatrixWorld();
    return { projection: Array.from(this.camera.projectionMatrix.elements),
             view: Array.from(this.camera.matrixWorldInverse.elements),
             width: this.width, height: this.height };
  }
  measureFps(seconds) {
    return new Promise((resolve) => {
      const start = this.playedFrames, t0 = performance.now();
      this.simSpeed = (this.times[this.count - 1] - this.times[0]) / Math.max(seconds, 1e-3);
      this.loop = true;
      this.play();
      setTimeout(() => {
        const frames = this.playedFrames - start, dt = (performance.now() - t0) / 1000;
        this.pause();
        this.loop = false;
        resolve(frames / dt);
      }, seconds * 1000);
    });
  }
}

function start() {
  try {
    const viewer = new Viewer(loadData());
    window.tethysView = viewer;
    document.getElementById('title').textContent = viewer.meta.title;
    document.getElementById('status').textContent = viewer.meta.status;
    document.getElementById('legend-min').textContent = formatNumber(viewer.meta.tension_range[0]);
    document.getElementById('legend-max').textContent = formatNumber(viewer.meta.tension_range[1]);
    if (viewer.meta.autoplay) viewer.play();
  } catch (e) {
    document.getElementById('status').textContent = 'cannot show this run: ' + e.message;
    throw e;
  }
}

start();
