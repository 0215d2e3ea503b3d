// The viewer of rugosa's HTML report. The page carries its data (written by `rugosa report`):
//   #rugosa-summary  the segment run's summary.json
//   #rugosa-meshes   one entry per mesh (the analysis levels, then the input; or, after --remesh, the remeshed
//                    copy and the user's original), with its sizes, region palette,
//                    measures (name, min, max, histogram) and the id of its binary blob
//   #rugosa-blob-*   base64 of: float32 positions[3V] | uint32 triangles[3F] | uint32 labels[F] |
//                    float32 measure values[V] per measure | uint8 classes[V] (when the entry has classes)
// Everything is little endian. The page works offline from file://: three.js is bundled into this script.

import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

const $ = (id) => document.getElementById(id);

function readJson(id) {
  return JSON.parse($(id).textContent);
}

function decodeBase64(text) {
  const s = text.trim();
  if (typeof Uint8Array.fromBase64 === 'function') return Uint8Array.fromBase64(s);
  const bin = atob(s);
  const out = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; ++i) out[i] = bin.charCodeAt(i);
  return out;
}

// Blue (0), cyan, green, yellow, red (1): the scale of rugosa's roughness maps (as in the paper's Fig. 4).
export function colorScale(t) {
  t = Math.min(1, Math.max(0, t));
  const c = (x) => Math.min(1, Math.max(0, x));
  return [c(Math.min(4 * t - 1.5, -4 * t + 4.5)), c(Math.min(4 * t - 0.5, -4 * t + 3.5)), c(Math.min(4 * t + 0.5, -4 * t + 2.5))];
}
const css = (rgb01) => `rgb(${rgb01.map((x) => Math.round(255 * x)).join(',')})`;
const gradient = () => `linear-gradient(to right, ${[0, 0.25, 0.5, 0.75, 1].map((t) => css(colorScale(t))).join(', ')})`;
const fmt = (x, digits = 3) => (x === null || x === undefined ? 'none' : typeof x === 'number' ? (Math.abs(x) >= 1e4 || (x !== 0 && Math.abs(x) < 1e-3) ? x.toExponential(2) : +x.toPrecision(digits)) : String(x));
const esc = (s) => String(s).replace(/[&<>"]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' })[c]);

// One mesh of the report, decoded on first use.
class MeshData {
  constructor(entry) {
    this.entry = entry;
    const bytes = decodeBase64($(entry.blob).textContent);
    const V = entry.vertices, F = entry.faces;
    let at = bytes.byteOffset;
    const buf = bytes.buffer;
    const take = (Type, n) => {
      const a = new Type(buf, at, n);
      at += n * Type.BYTES_PER_ELEMENT;
      return a;
    };
    this.positions = take(Float32Array, 3 * V);
    this.triangles = take(Uint32Array, 3 * F);
    this.labels = take(Uint32Array, F);
    this.measures = entry.measures.map((m) => ({ ...m, values: take(Float32Array, V) }));
    this.classes = entry.classes > 0 ? take(Uint8Array, V) : null;
    this.buildGeometry();
  }

  // Three vertices per face, so that region colours stay flat; normals averaged per vertex for smooth shading.
  buildGeometry() {
    const { positions: P, triangles: T } = this;
    const V = this.entry.vertices, F = this.entry.faces;
    const normals = new Float32Array(3 * V);
    for (let f = 0; f < F; ++f) {
      const a = 3 * T[3 * f], b = 3 * T[3 * f + 1], c = 3 * T[3 * f + 2];
      const ux = P[b] - P[a], uy = P[b + 1] - P[a + 1], uz = P[b + 2] - P[a + 2];
      const vx = P[c] - P[a], vy = P[c + 1] - P[a + 1], vz = P[c + 2] - P[a + 2];
      const nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
      for (const v of [a, b, c]) {
        normals[v] += nx;
        normals[v + 1] += ny;
        normals[v + 2] += nz;
      }
    }
    const pos = new Float32Array(9 * F), nor = new Float32Array(9 * F);
    for (let k = 0; k < 3 * F; ++k) {
      const v = 3 * T[k];
      pos.set(P.subarray(v, v + 3), 3 * k);
      const l = Math.hypot(normals[v], normals[v + 1], normals[v + 2]) || 1;
      nor[3 * k] = normals[v] / l;
      nor[3 * k + 1] = normals[v + 1] / l;
      nor[3 * k + 2] = normals[v + 2] / l;
    }
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(pos, 3));
    g.setAttribute('normal', new THREE.BufferAttribute(nor, 3));
    g.setAttribute('color', new THREE.BufferAttribute(new Float32Array(9 * F), 3));
    g.computeBoundingSphere();
    this.geometry = g;
    const edges = new THREE.BufferGeometry();
    const idx = new Uint32Array(6 * F);
    for (let f = 0; f < F; ++f)
      for (let k = 0; k < 3; ++k) {
        idx[6 * f + 2 * k] = T[3 * f + k];
        idx[6 * f + 2 * k + 1] = T[3 * f + ((k + 1) % 3)];
      }
    edges.setAttribute('position', new THREE.BufferAttribute(P, 3));
    edges.setIndex(new THREE.BufferAttribute(idx, 1));
    this.edges = edges;
  }

  // Colours of a view, as sRGB triples in [0, 1] per face corner.
  paint(view) {
    const color = this.geometry.getAttribute('color');
    const out = color.array, T = this.triangles, F = this.entry.faces;
    const tmp = new THREE.Color();
    const put = (k, rgb) => {
      tmp.setRGB(rgb[0], rgb[1], rgb[2], THREE.SRGBColorSpace);
      out[3 * k] = tmp.r;
      out[3 * k + 1] = tmp.g;
      out[3 * k + 2] = tmp.b;
    };
    if (view.kind === 'regions') {
      const pal = this.entry.palette.map((c) => c.map((x) => x / 255));
      for (let f = 0; f < F; ++f) for (let k = 0; k < 3; ++k) put(3 * f + k, pal[this.labels[f]]);
    } else if (view.kind === 'classes') {
      const K = Math.max(2, this.entry.classes);
      const pal = Array.from({ length: K }, (_, i) => colorScale(i / (K - 1)));
      for (let k = 0; k < 3 * F; ++k) put(k, pal[this.classes[T[k]]]);
    } else {
      const m = this.measures[view.index];
      const span = m.max > m.min ? m.max - m.min : 1;
      for (let k = 0; k < 3 * F; ++k) put(k, colorScale((m.values[T[k]] - m.min) / span));
    }
    color.needsUpdate = true;
  }
}

class Report {
  constructor() {
    this.summary = readJson('rugosa-summary');
    this.entries = readJson('rugosa-meshes');
    this.cache = new Map();
    this.errors = [];
    this.setupControls();
    this.setupScene();
    this.fillTables();
    this.drawHistograms();
    this.select(this.entries.findIndex((e) => e.level === this.summary.parameters?.color_level) >= 0
      ? this.entries.findIndex((e) => e.level === this.summary.parameters.color_level) : 0, 'regions');
  }

  setupControls() {
    const s = this.summary;
    const levels = `${s.subdivision_levels} subdivision levels · ${this.entries.filter((e) => e.level >= 0).length} analysis levels segmented`;
    const hd = s.remesh?.hausdorff_percent_of_diagonal;
    $('subtitle').textContent = s.remesh
      ? `${s.input} · ${(s.original_faces ?? 0).toLocaleString()} faces · remeshed into ${(s.remeshed_faces ?? s.faces).toLocaleString()} faces (Hausdorff ${fmt(hd?.max)}% of the diagonal) · ${levels}`
      : `${s.input} · ${s.faces.toLocaleString()} faces · ${levels}`;
    const out = (s.viewer?.left_out || []).map((m) => `The ${m.mesh} mesh (${m.faces.toLocaleString()} faces) is not in the viewer: it has more faces than the limit of ${m.limit.toLocaleString()} (rugosa report --max-input-faces).`);
    $('left-out').textContent = out.join(' ');
    $('left-out').hidden = !out.length;
    const level = $('level');
    this.entries.forEach((e, i) => level.add(new Option(e.title, String(i))));
    level.addEventListener('change', () => this.select(+level.value, $('view').value));
    $('view').addEventListener('change', () => this.select(this.current, $('view').value));
    $('wireframe').addEventListener('change', () => this.render());
    $('shading').addEventListener('change', () => this.applyMaterial());
    $('reset').addEventListener('click', () => this.look('reset'));
    const up = $('up');
    up.value = (this.summary.viewer?.up || '+Y').toUpperCase();
    if (!up.value) up.value = '+Y';
    up.addEventListener('change', () => {
      this.makeControls();
      this.look('reset');
    });
    for (const b of document.querySelectorAll('[data-look]')) b.addEventListener('click', () => this.look(b.dataset.look));
  }

  setupScene() {
    const canvas = $('canvas');
    try {
      this.renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
    } catch (e) {
      const m = $('message');
      m.style.display = 'flex';
      m.textContent = 'This browser cannot show WebGL: the tables and histograms below still hold every result.';
      this.renderer = null;
      return;
    }
    this.renderer.setPixelRatio(Math.min(2, window.devicePixelRatio || 1));
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(0xe9edf2);
    this.camera = new THREE.PerspectiveCamera(35, 1, 0.001, 1000);
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x8890a0, 1.6));
    this.light = new THREE.DirectionalLight(0xffffff, 1.6);
    this.scene.add(this.light);
    this.makeControls();
    this.lit = new THREE.MeshLambertMaterial({ vertexColors: true, polygonOffset: true, polygonOffsetFactor: 1, polygonOffsetUnits: 1 });
    this.flat = new THREE.MeshBasicMaterial({ vertexColors: true, polygonOffset: true, polygonOffsetFactor: 1, polygonOffsetUnits: 1 });
    this.mesh = new THREE.Mesh(new THREE.BufferGeometry(), this.lit);
    this.wire = new THREE.LineSegments(new THREE.BufferGeometry(), new THREE.LineBasicMaterial({ color: 0x1b2230, transparent: true, opacity: 0.45 }));
    this.scene.add(this.mesh, this.wire);
    new ResizeObserver(() => this.resize()).observe($('stage'));
    this.resize();
  }

  // The up axis and the front direction it implies (y up: look from +z; z up: from -y; x up: from +z).
  axes() {
    const v = $('up').value;
    const sign = v[0] === '-' ? -1 : 1;
    const axis = { X: 0, Y: 1, Z: 2 }[v[1]];
    const up = new THREE.Vector3().setComponent(axis, sign);
    // The front rugosa found for the up axis the page was written with (as its snapshots take it), else a fixed one.
    const given = this.summary.viewer?.front;
    const front = given && v === (this.summary.viewer?.up || '').toUpperCase()
      ? new THREE.Vector3(...given)
      : new THREE.Vector3().setComponent(axis === 2 ? 1 : 2, axis === 2 ? -sign : sign);
    return { up, front, right: new THREE.Vector3().crossVectors(up, front) };
  }

  // OrbitControls turns about camera.up as it is when they are made.
  makeControls() {
    if (!this.renderer) return;
    this.controls?.dispose();
    this.camera.up.copy(this.axes().up);
    this.controls = new OrbitControls(this.camera, $('canvas'));
    this.controls.enableDamping = false;
    this.controls.addEventListener('change', () => this.render());
  }

  resize() {
    if (!this.renderer) return;
    const stage = $('stage');
    this.renderer.setSize(stage.clientWidth, stage.clientHeight, false);
    this.camera.aspect = stage.clientWidth / Math.max(1, stage.clientHeight);
    this.camera.updateProjectionMatrix();
    this.render();
  }

  data(i) {
    if (!this.cache.has(i)) this.cache.set(i, new MeshData(this.entries[i]));
    return this.cache.get(i);
  }

  viewsOf(entry) {
    const views = [{ key: 'regions', title: 'Segmentation (regions)', kind: 'regions' }];
    if (entry.classes > 0) views.push({ key: 'classes', title: this.absolute() ? 'Classes (absolute scale)' : `K-means classes (K = ${entry.classes})`, kind: 'classes' });
    entry.measures.forEach((m, index) => views.push({ key: `measure:${m.name}`, title: `Measure: ${m.name}`, kind: 'measure', index }));
    return views;
  }

  select(i, viewKey) {
    const entry = this.entries[i];
    const views = this.viewsOf(entry);
    const view = views.find((v) => v.key === viewKey) || views[0];
    const viewSelect = $('view');
    viewSelect.replaceChildren(...views.map((v) => new Option(v.title, v.key)));
    viewSelect.value = view.key;
    $('level').value = String(i);
    const first = this.current === undefined;
    this.current = i;
    this.view = view;
    const d = this.data(i);
    d.paint(view);
    if (this.renderer) {
      this.mesh.geometry = d.geometry;
      this.wire.geometry = d.edges;
      if (first) this.look('reset');
    }
    this.showLegend(entry, view);
    this.fillRegions(entry);
    this.highlightLevel(entry);
    this.render();
    document.body.dataset.level = String(entry.level);
    document.body.dataset.view = view.key;
    document.body.dataset.ready = '1';
  }

  applyMaterial() {
    if (!this.renderer) return;
    this.mesh.material = $('shading').checked ? this.lit : this.flat;
    this.render();
  }

  look(where) {
    if (!this.renderer) return;
    const sphere = this.data(this.current).geometry.boundingSphere;
    const { up, front, right } = this.axes();
    const weights = {
      reset: [0.55, 0.35, 1], front: [0, 0, 1], back: [0, 0, -1], left: [-1, 0, 0], right: [1, 0, 0], top: [0, 1, 0.0001], bottom: [0, -1, 0.0001],
    }[where];
    const dir = new THREE.Vector3().addScaledVector(right, weights[0]).addScaledVector(up, weights[1]).addScaledVector(front, weights[2]).normalize();
    const dist = sphere.radius / Math.sin(THREE.MathUtils.degToRad(this.camera.fov / 2)) * 1.08;
    this.controls.target.copy(sphere.center);
    this.camera.position.copy(sphere.center).addScaledVector(dir, dist);
    this.camera.near = dist / 100;
    this.camera.far = dist * 10;
    this.camera.up.copy(up);
    this.camera.updateProjectionMatrix();
    this.controls.update();
    this.render();
  }

  render() {
    if (!this.renderer || this.current === undefined) return;
    this.wire.visible = $('wireframe').checked;
    this.light.position.copy(this.camera.position);
    this.renderer.render(this.scene, this.camera);
  }

  showLegend(entry, view) {
    const el = $('legend');
    if (view.kind === 'measure') {
      const m = entry.measures[view.index];
      el.innerHTML = `<div><b>${esc(m.name)}</b> per vertex${m.description ? ` · ${esc(m.description)}` : ''}</div><div class="bar" style="background:${gradient()}"></div><div class="ends"><span>min ${fmt(m.min, 4)}</span><span>max ${fmt(m.max, 4)}</span></div>`;
    } else if (view.kind === 'classes') {
      const K = Math.max(2, entry.classes);
      const title = this.absolute() ? `<b>Classes</b> (1 = rough: normal_roughness above ${fmt(this.summary.parameters.rough_above, 3)})` : '<b>K-means classes</b> (0 = smoothest)';
      el.innerHTML = `<div>${title}</div><div class="swatches">${Array.from({ length: entry.classes }, (_, k) => `<span><span class="swatch" style="background:${css(colorScale(k / (K - 1)))}"></span>class ${k}</span>`).join('')}</div>`;
    } else {
      el.innerHTML = `<div><b>${entry.palette.length} regions</b> · colours as in the region table</div>`;
    }
  }

  // Classes from the absolute scale (rugosa's default) rather than from K-means (--paper).
  absolute() {
    return this.summary.parameters?.classify === 'absolute';
  }

  levelSummary(entry) {
    return (this.summary.levels || []).find((l) => l.level === (entry.level >= 0 ? entry.level : entry.colored_by));
  }

  fillRegions(entry) {
    const l = this.levelSummary(entry);
    $('regions-title').textContent = entry.level >= 0 ? `Regions of level ${entry.level}` : `Regions (${entry.key} coloured by level ${entry.colored_by})`;
    const absolute = this.absolute();
    const rows = (l?.region_list || []).map((r) => `<tr><td><span class="swatch" style="background:rgb(${entry.palette[r.label].join(',')})"></span>${r.label}</td><td>${esc(r.roughness_class ?? '')}</td><td class="num">${r.faces.toLocaleString()}</td><td class="num">${fmt(r.area)}</td><td class="num">${fmt(absolute ? r.absolute_roughness : r.mean_roughness)}</td></tr>`);
    const feature = (this.summary.parameters?.features || [])[0] || 'the first feature';
    const roughnessTitle = absolute ? 'Mean normal_roughness of the region: normal details beyond the smooth surface, over the edge length' : `Mean over the region's vertices of ${esc(feature)}, normalised to [0, 1] on this level`;
    $('regions').innerHTML = `<thead><tr><th>region</th><th title="The class most of the region's vertices are in">class</th><th class="num">faces</th><th class="num">area</th><th class="num" title="${roughnessTitle}">${absolute ? 'absolute roughness' : 'mean roughness'}</th></tr></thead><tbody>${rows.join('')}</tbody>`;
    $('regions-note').textContent = absolute
      ? `Class: rough where most of the region's vertices have normal_roughness above ${fmt(this.summary.parameters.rough_above, 3)}. Absolute roughness: the region's mean normal_roughness (normal details beyond the smooth surface, over the edge length), the same scale on every mesh and level.`
      : `Class: the K-means class most of the region's vertices are in (rough or smooth for two classes). Mean roughness: the region's mean of ${feature}, normalised to [0, 1] on this level, so it compares regions of one level, not meshes.`;
  }

  highlightLevel(entry) {
    for (const tr of document.querySelectorAll('#levels tbody tr, #histograms tbody tr')) tr.classList.toggle('current', tr.dataset.level === String(entry.level));
  }

  fillTables() {
    const s = this.summary;
    const params = Object.entries(s.parameters || {}).map(([k, v]) => `<tr><th>${esc(k)}</th><td>${esc(Array.isArray(v) ? v.join(', ') : v === null ? 'none' : v)}</td></tr>`);
    if (s.remesh) params.unshift(`<tr><th>original</th><td>${esc(s.input)}</td></tr>`, `<tr><th>original faces</th><td>${(s.original_faces ?? 0).toLocaleString()}</td></tr>`, `<tr><th>remeshed faces</th><td>${(s.remeshed_faces ?? s.faces).toLocaleString()}</td></tr>`);
    else params.unshift(`<tr><th>input</th><td>${esc(s.input)}</td></tr>`, `<tr><th>input faces</th><td>${s.faces.toLocaleString()}</td></tr>`);
    if (s.remesh) {
      const r = s.remesh, hd = r.hausdorff_percent_of_diagonal || {}, t = r.topology || {};
      const topo = (x) => (x ? `genus ${x.genus}, ${x.components} components, ${x.boundary_loops} boundary loops` : '');
      const rows = [
        ['levels', `${r.levels} (rugosa info finds ${r.recovered_levels})`],
        ['base', `${r.base?.faces?.toLocaleString()} faces, ${r.base?.attempts} attempts`],
        ['output', `${r.output?.vertices?.toLocaleString()} vertices, ${r.output?.faces?.toLocaleString()} faces`],
        ['Hausdorff distance', `max ${fmt(hd.max)}%, RMS ${fmt(hd.rms)}% of the bounding-box diagonal (original to remeshed ${fmt(hd.input_to_output_max)}%, remeshed to original ${fmt(hd.output_to_input_max)}%)`],
        ['flipped faces', r.flipped_faces], ['degenerate faces', r.degenerate_faces],
        ['uniformity', `local edge lengths within ${fmt(r.edge_length_ratio)}x (95th over 5th percentile)`],
        ['details', `${fmt(r.tangential_percent)}% tangential (of the coefficient lengths)`],
        ['topology', `${topo(t.output)} (original: ${topo(t.input)})`],
        ['targets missed', (r.missed_targets || []).length ? r.missed_targets.join('; ') : 'none'],
        ['seconds', fmt(s.seconds?.remesh)],
      ];
      $('remesh').innerHTML = `<tbody>${rows.map(([k, v]) => `<tr><th>${esc(k)}</th><td>${esc(v)}</td></tr>`).join('')}</tbody>`;
      $('remesh-section').hidden = false;
    }
    const secs = s.seconds || {};
    params.push(`<tr><th>seconds</th><td>${Object.entries(secs).map(([k, v]) => `${esc(k)} ${fmt(v)}`).join(' · ')}</td></tr>`);
    $('parameters').innerHTML = `<tbody>${params.join('')}</tbody>`;
    const head = '<thead><tr><th>level</th><th class="num">faces</th><th class="num">clusters</th><th class="num">grown regions</th><th class="num">regions</th><th class="num">merge threshold</th><th class="num">features s</th><th class="num">k-means s</th><th class="num">growing s</th><th class="num">merging s</th></tr></thead>';
    const rows = (s.levels || []).map((l) => `<tr data-level="${l.level}"><td>${l.level}</td><td class="num">${l.faces.toLocaleString()}</td><td class="num">${l.clusters}</td><td class="num">${l.grown_regions}</td><td class="num">${l.regions}</td><td class="num">${fmt(l.threshold_used)}</td>${['features', 'kmeans', 'growing', 'merging'].map((k) => `<td class="num">${fmt(l.seconds?.[k] ?? 0)}</td>`).join('')}</tr>`);
    $('levels').innerHTML = head + `<tbody>${rows.join('')}</tbody>`;
  }

  drawHistograms() {
    const levels = this.entries.filter((e) => e.level >= 0 && e.measures.length);
    if (!levels.length) return;
    const names = levels[0].measures.map((m) => m.name);
    const W = 190, H = 92;
    const svg = (m) => {
      const peak = Math.max(1, ...m.histogram);
      const n = m.histogram.length, bw = (W - 8) / n;
      const bars = m.histogram.map((c, b) => {
        const h = ((H - 22) * c) / peak;
        return `<rect class="bar" x="${(4 + b * bw).toFixed(1)}" y="${(H - 16 - h).toFixed(1)}" width="${(bw * 0.88).toFixed(1)}" height="${h.toFixed(1)}" fill="${css(colorScale((b + 0.5) / n))}"><title>${fmt(m.min + ((m.max - m.min) * b) / n)} to ${fmt(m.min + ((m.max - m.min) * (b + 1)) / n)}: ${c}</title></rect>`;
      });
      return `<svg width="${W}" height="${H}" viewBox="0 0 ${W} ${H}" role="img" aria-label="${esc(m.name)}"><line x1="2" x2="${W - 2}" y1="${H - 16}" y2="${H - 16}" stroke="#9aa3b0"/>${bars.join('')}<text x="4" y="${H - 3}" font-size="10" fill="#5b6575">${fmt(m.min)}</text><text x="${W - 4}" y="${H - 3}" font-size="10" fill="#5b6575" text-anchor="end">${fmt(m.max)}</text></svg>`;
    };
    const head = `<thead><tr><th>level</th>${names.map((n) => `<th>${esc(n)}</th>`).join('')}</tr></thead>`;
    const rows = levels.map((e) => `<tr data-level="${e.level}"><th>${e.level}</th>${e.measures.map((m) => `<td>${svg(m)}</td>`).join('')}</tr>`);
    $('histograms').innerHTML = `<table>${head}<tbody>${rows.join('')}</tbody></table><p class="note">Each plot: the per-vertex values of one level, ${levels[0].measures[0].histogram.length} bins from its min to its max, coloured by the scale of the maps.</p>`;
  }
}

function start() {
  try {
    window.rugosaReport = new Report();
  } catch (e) {
    const m = $('message');
    m.style.display = 'flex';
    m.textContent = `The report could not be shown: ${e.message}`;
    throw e;
  }
}

if (document.readyState === 'loading') document.addEventListener('DOMContentLoaded', start);
else start();
