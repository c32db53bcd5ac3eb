// The cockpit's page: a 2-D map drawn from the world model on a canvas (no tiles), a 3-D view
// with three.js when it loads (the 2-D view never depends on it), instruments, and the
// controls. Live data arrive as server-sent events (/api/events); every command goes to
// /api/request, where the server checks it. Positions are the world's local frame: north,
// east, altitude up, metres.

const state = { world: null, vehicle: null, link: null, track: [], points: [], plan: [], trajectory: [],
                decision: null, beams: [], popups: [], goal: null, start: null, via: [], events: 0, lastEventMs: 0 };
window.cockpit = state;  // for tests and the curious

// --- the 2-D map ---------------------------------------------------------------------------
const canvas = document.getElementById('map');
const ctx = canvas.getContext('2d');
let view = { n0: 0, e0: 0, scale: 1 };  // pixel = (east - e0) * scale, (n0 - north) * scale

function fitView() {
  const b = state.world.bounds;
  const sx = canvas.width / (b.east_max_m - b.east_min_m), sy = canvas.height / (b.north_max_m - b.north_min_m);
  view.scale = Math.min(sx, sy) * 0.96;
  view.e0 = b.east_min_m - (canvas.width / view.scale - (b.east_max_m - b.east_min_m)) / 2;
  view.n0 = b.north_max_m + (canvas.height / view.scale - (b.north_max_m - b.north_min_m)) / 2;
}
const px = (n, e) => [(e - view.e0) * view.scale, (view.n0 - n) * view.scale];
const ne = (x, y) => [view.n0 - y / view.scale, x / view.scale + view.e0];
window.cockpitView = { px, ne, groundAt };  // the map's transform and the terrain drawn, for tests

function polyline(points, style, width = 1.5) {
  if (points.length < 2) return;
  ctx.strokeStyle = style; ctx.lineWidth = width; ctx.beginPath();
  points.forEach((p, i) => { const [x, y] = px(p[0], p[1]); i ? ctx.lineTo(x, y) : ctx.moveTo(x, y); });
  ctx.stroke();
}

// The terrain's colour at a height: green lowlands to brown heights over the world's range.
function tint(h, view) {
  const f = view.max_m > view.min_m ? (h - view.min_m) / (view.max_m - view.min_m) : 0;
  return [110 + 90 * f, 150 + 20 * f - 40 * f * f, 100 - 20 * f];
}
// Shading of a post from the sun in the north-west at 45 degrees (the cartographers' usual one).
function shade(view, r, c) {
  const H = (rr, cc) => view.heights_m[Math.min(view.rows - 1, Math.max(0, rr)) * view.cols + Math.min(view.cols - 1, Math.max(0, cc))];
  const dn = (H(r + 1, c) - H(r - 1, c)) / (2 * view.step_m), de = (H(r, c + 1) - H(r, c - 1)) / (2 * view.step_m);
  const normal = [-dn, -de, 1], len = Math.hypot(...normal);
  const sun = [Math.SQRT1_2 * Math.SQRT1_2, -Math.SQRT1_2 * Math.SQRT1_2, Math.SQRT1_2];  // north-west, 45 deg up
  return Math.max(0, (normal[0] * sun[0] + normal[1] * sun[1] + normal[2] * sun[2]) / len);
}
// The terrain drawn once into an image of one pixel per post, scaled onto the map after.
let terrainImage = null;
function makeTerrainImage() {
  const view = state.world.terrain_view;
  if (!view || view.type !== 'grid') return;
  const img = document.createElement('canvas');
  img.width = view.cols; img.height = view.rows;
  const g = img.getContext('2d'), data = g.createImageData(view.cols, view.rows);
  for (let r = 0; r < view.rows; ++r)
    for (let c = 0; c < view.cols; ++c) {
      const [red, green, blue] = tint(view.heights_m[r * view.cols + c], view);
      const light = 0.55 + 0.6 * shade(view, r, c);
      const i = ((view.rows - 1 - r) * view.cols + c) * 4;  // image rows run south from the north edge
      data.data[i] = Math.min(255, red * light); data.data[i + 1] = Math.min(255, green * light);
      data.data[i + 2] = Math.min(255, blue * light); data.data[i + 3] = 255;
    }
  g.putImageData(data, 0, 0);
  terrainImage = img;
}

function draw2d() {
  ctx.fillStyle = '#fbfbf8'; ctx.fillRect(0, 0, canvas.width, canvas.height);
  if (!state.world) return;
  const tv = state.world.terrain_view;
  if (terrainImage) {
    // Each pixel of the image is centred on its post.
    const [x0, y0] = px(tv.north_min_m + (tv.rows - 0.5) * tv.step_m, tv.east_min_m - 0.5 * tv.step_m);
    ctx.imageSmoothingEnabled = true;
    ctx.drawImage(terrainImage, x0, y0, tv.cols * tv.step_m * view.scale, tv.rows * tv.step_m * view.scale);
  }
  for (const b of state.world.buildings) {
    const top = b.top_alt_m;
    ctx.fillStyle = `hsl(30, 8%, ${Math.max(35, 80 - top / 4)}%)`;
    ctx.beginPath();
    b.footprint.forEach((p, i) => { const [x, y] = px(p[0], p[1]); i ? ctx.lineTo(x, y) : ctx.moveTo(x, y); });
    ctx.closePath(); ctx.fill();
  }
  polyline(state.trajectory, '#1565c0', 2);
  for (const p of state.plan) { const [x, y] = px(p[0], p[1]); ctx.fillStyle = '#1565c0'; ctx.fillRect(x - 3, y - 3, 6, 6); }
  polyline(state.track, '#d84315', 1.5);
  for (const b of state.beams) polyline([b.from, b.to], b.hit ? 'rgba(216,27,96,0.6)' : 'rgba(120,120,120,0.25)', 1);
  ctx.fillStyle = '#ad1457';
  for (const p of state.points) { const [x, y] = px(p[0], p[1]); ctx.fillRect(x - 2, y - 2, 4, 4); }
  if (state.decision) {
    for (const s of state.decision.sides) {
      polyline([s.apex, s.end], s.chosen ? '#2e7d32' : s.crossed ? 'rgba(0,0,0,0.25)' : s.trackable ? '#f9a825' : '#9e9e9e',
               s.chosen ? 3 : 1.5);
    }
  }
  // Pop-ups dropped from this page: in no map, so drawn from what was asked.
  ctx.setLineDash([4, 3]); ctx.strokeStyle = '#ad1457'; ctx.lineWidth = 1.5;
  for (const p of state.popups) {
    const [x, y] = px(p.at[0] + p.size_m / 2, p.at[1] - p.size_m / 2);
    ctx.strokeRect(x, y, p.size_m * view.scale, p.size_m * view.scale);
  }
  ctx.setLineDash([]);
  state.via.forEach((p, i) => {
    const [x, y] = px(p[0], p[1]);
    ctx.fillStyle = '#6a1b9a'; ctx.beginPath(); ctx.arc(x, y, 8, 0, 2 * Math.PI); ctx.fill();
    ctx.fillStyle = '#fff'; ctx.font = '11px system-ui'; ctx.textAlign = 'center'; ctx.fillText(String(i + 1), x, y + 4);
  });
  ctx.textAlign = 'start';
  for (const [p, colour] of [[state.goal, '#2e7d32'], [state.start, '#6a1b9a']]) {
    if (!p) continue;
    const [x, y] = px(p[0], p[1]);
    ctx.strokeStyle = colour; ctx.lineWidth = 2; ctx.beginPath(); ctx.arc(x, y, 7, 0, 2 * Math.PI); ctx.stroke();
  }
  const v = state.vehicle;
  if (v && v.position) {
    const [x, y] = px(v.position[0], v.position[1]);
    const yaw = v.attitude_rad ? v.attitude_rad.yaw : 0;
    ctx.save(); ctx.translate(x, y); ctx.rotate(yaw);
    ctx.fillStyle = state.link && state.link.lost ? '#888' : '#000';
    ctx.beginPath(); ctx.moveTo(0, -10); ctx.lineTo(6, 8); ctx.lineTo(0, 4); ctx.lineTo(-6, 8); ctx.closePath(); ctx.fill();
    ctx.restore();
  }
}

canvas.addEventListener('click', (ev) => {
  const r = canvas.getBoundingClientRect();
  const p = ne(ev.clientX - r.left, ev.clientY - r.top);
  const mode = ev.shiftKey ? 'start' : $('clickmode').value;
  const b = state.world.bounds;
  if (!(p[0] >= b.north_min_m && p[0] <= b.north_max_m && p[1] >= b.east_min_m && p[1] <= b.east_max_m)) {
    say(`that ${mode} is off the map`, true); return;
  }
  if (mode === 'start') state.start = p;
  else if (mode === 'waypoint') {
    if (state.via.length >= 50) { say('at most 50 waypoints before the goal', true); return; }
    const last = state.via[state.via.length - 1];
    if (last && Math.hypot(last[0] - p[0], last[1] - p[1]) < 5) return;  // a double click, not a new waypoint
    state.via.push(p);
  } else state.goal = p;
  draw2d();
});

// --- the 3-D view (three.js, when it loads) --------------------------------------------------
let three = null;
async function init3d() {
  try {
    const THREE = await import('three');
    const holder = document.getElementById('view3d');
    const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    renderer.setSize(holder.clientWidth, holder.clientHeight);
    holder.appendChild(renderer.domElement);
    const scene = new THREE.Scene();
    scene.background = new THREE.Color(0xdfe8ee);
    const camera = new THREE.PerspectiveCamera(50, holder.clientWidth / holder.clientHeight, 1, 20000);
    scene.add(new THREE.HemisphereLight(0xffffff, 0x667755, 1.1));
    const sun = new THREE.DirectionalLight(0xffffff, 0.8); sun.position.set(-1, 2, 1); scene.add(sun);
    // three.js is y up: x east, y altitude, z south.
    const at = (n, e, alt) => new THREE.Vector3(e, alt, -n);
    const b = state.world.bounds;
    const tv = state.world.terrain_view;
    if (tv && tv.type === 'grid') {
      // The terrain's posts as a mesh, tinted by height as in the 2-D view.
      const positions = new Float32Array(tv.rows * tv.cols * 3), colours = new Float32Array(tv.rows * tv.cols * 3);
      for (let r = 0; r < tv.rows; ++r)
        for (let c = 0; c < tv.cols; ++c) {
          const k = r * tv.cols + c, h = tv.heights_m[k];
          const p = at(tv.north_min_m + r * tv.step_m, tv.east_min_m + c * tv.step_m, h);
          positions.set([p.x, p.y, p.z], 3 * k);
          colours.set(tint(h, tv).map((v) => v / 255), 3 * k);
        }
      const index = [];
      for (let r = 0; r + 1 < tv.rows; ++r)
        for (let c = 0; c + 1 < tv.cols; ++c) {
          const k = r * tv.cols + c;
          index.push(k, k + 1, k + tv.cols, k + 1, k + tv.cols + 1, k + tv.cols);
        }
      const geometry = new THREE.BufferGeometry();
      geometry.setAttribute('position', new THREE.BufferAttribute(positions, 3));
      geometry.setAttribute('color', new THREE.BufferAttribute(colours, 3));
      geometry.setIndex(index);
      geometry.computeVertexNormals();
      scene.add(new THREE.Mesh(geometry, new THREE.MeshLambertMaterial({ vertexColors: true, side: THREE.DoubleSide })));
      document.body.dataset.terrainPosts = String(tv.rows * tv.cols);
    } else {
      const ground = new THREE.Mesh(new THREE.PlaneGeometry(b.east_max_m - b.east_min_m, b.north_max_m - b.north_min_m),
                                    new THREE.MeshLambertMaterial({ color: 0xb9c8a8 }));
      ground.rotation.x = -Math.PI / 2;
      ground.position.copy(at((b.north_min_m + b.north_max_m) / 2, (b.east_min_m + b.east_max_m) / 2, tv ? tv.height_m || 0 : 0));
      scene.add(ground);
    }
    const material = new THREE.MeshLambertMaterial({ color: 0x9e9a93 });
    for (const bd of state.world.buildings) {
      const shape = new THREE.Shape(bd.footprint.map((p) => new THREE.Vector2(p[1], p[0])));
      const geometry = new THREE.ExtrudeGeometry(shape, { depth: bd.top_alt_m - bd.base_alt_m, bevelEnabled: false });
      geometry.rotateX(-Math.PI / 2);  // the shape's (east, north) plane onto the ground, extruded up
      geometry.translate(0, bd.base_alt_m, 0);
      scene.add(new THREE.Mesh(geometry, material));
    }
    const aircraft = new THREE.Mesh(new THREE.ConeGeometry(4, 14, 12), new THREE.MeshLambertMaterial({ color: 0xd84315 }));
    aircraft.geometry.rotateX(-Math.PI / 2);  // nose along -z: north
    scene.add(aircraft);
    const lineOf = (colour) => { const l = new THREE.Line(new THREE.BufferGeometry(), new THREE.LineBasicMaterial({ color: colour })); scene.add(l); return l; };
    const segmentsOf = () => {
      const l = new THREE.LineSegments(new THREE.BufferGeometry(), new THREE.LineBasicMaterial({ vertexColors: true }));
      scene.add(l); return l;
    };
    three = { THREE, renderer, scene, camera, aircraft, at, track: lineOf(0xd84315), plan: lineOf(0x1565c0),
              points: new THREE.Points(new THREE.BufferGeometry(), new THREE.PointsMaterial({ color: 0xad1457, size: 4 })),
              beams: segmentsOf(), sides: segmentsOf(), popups: new THREE.Group(), popupsDrawn: 0 };
    scene.add(three.points);
    scene.add(three.popups);
    camera.position.copy(at(b.north_min_m - 300, (b.east_min_m + b.east_max_m) / 2, 600));
    camera.lookAt(at((b.north_min_m + b.north_max_m) / 2, (b.east_min_m + b.east_max_m) / 2, 0));
    document.body.dataset.webgl = 'ok';
  } catch (e) {
    document.getElementById('view3d').querySelector('.label').textContent = `3-D: unavailable (${e.message})`;
    document.body.dataset.webgl = 'none';
  }
}

function draw3d() {
  if (!three) return;
  const { at, aircraft, camera, renderer, scene } = three;
  const v = state.vehicle;
  if (v && v.position) {
    aircraft.position.copy(at(v.position[0], v.position[1], v.position[2]));
    if (v.attitude_rad) aircraft.rotation.set(v.attitude_rad.pitch, -v.attitude_rad.yaw, -v.attitude_rad.roll, 'YXZ');
    const behind = at(v.position[0] - 250 * Math.cos(v.attitude_rad ? v.attitude_rad.yaw : 0),
                      v.position[1] - 250 * Math.sin(v.attitude_rad ? v.attitude_rad.yaw : 0), v.position[2] + 120);
    camera.position.lerp(behind, 0.2);
    camera.lookAt(aircraft.position);
  }
  const set = (obj, pts, alt) => obj.geometry.setFromPoints(pts.map((p) => at(p[0], p[1], alt !== undefined ? alt : p[2])));
  set(three.track, state.track);
  set(three.plan, state.trajectory, state.plan.length ? state.plan[0][2] : 0);
  set(three.points, state.points);
  // Lines with a colour per vertex: the last beams, and the sides weighed at the last decision.
  const segments = (obj, list) => {
    const pos = [], col = [];
    for (const [a, b, colour] of list) {
      const c = new three.THREE.Color(colour);
      for (const p of [a, b]) { const v = at(p[0], p[1], p[2]); pos.push(v.x, v.y, v.z); col.push(c.r, c.g, c.b); }
    }
    obj.geometry.setAttribute('position', new three.THREE.Float32BufferAttribute(pos, 3));
    obj.geometry.setAttribute('color', new three.THREE.Float32BufferAttribute(col, 3));
  };
  segments(three.beams, state.beams.map((bm) => [bm.from, bm.to, bm.hit ? 0xd81b60 : 0x999999]));
  const d = state.decision, alt = d && d.alt_m !== undefined ? d.alt_m : (v && v.position ? v.position[2] : 0);
  segments(three.sides, d ? d.sides.map((sd) => [[sd.apex[0], sd.apex[1], alt], [sd.end[0], sd.end[1], alt],
    sd.chosen ? 0x2e7d32 : sd.crossed ? 0x777777 : sd.trackable ? 0xf9a825 : 0x9e9e9e]) : []);
  // Pop-ups dropped from this page, as orange wire boxes from the ground to their tops.
  for (; three.popupsDrawn < state.popups.length; ++three.popupsDrawn) {
    const pp = state.popups[three.popupsDrawn], ground = groundAt(pp.at[0], pp.at[1]);
    const box = new three.THREE.LineSegments(new three.THREE.EdgesGeometry(new three.THREE.BoxGeometry(pp.size_m, pp.height_m, pp.size_m)),
                                             new three.THREE.LineBasicMaterial({ color: 0xad1457 }));
    box.position.copy(at(pp.at[0], pp.at[1], ground + pp.height_m / 2));
    three.popups.add(box);
  }
  renderer.render(scene, camera);
}

// --- instruments and messages ---------------------------------------------------------------
const $ = (id) => document.getElementById(id);
function instruments() {
  const l = state.link, v = state.vehicle;
  const linkEl = $('link');
  if (!l || !l.heard) { linkEl.textContent = 'no vehicle'; linkEl.className = 'lost'; }
  else { linkEl.textContent = l.lost ? `link lost (${l.age_s.toFixed(1)} s)` : `vehicle ${v.system_id}${v.simulated ? ' (simulated)' : ''}`;
         linkEl.className = l.lost ? 'lost' : 'ok'; }
  $('age').textContent = l && l.age_s !== null ? `${l.age_s.toFixed(1)} s ago` : '-';
  if (!v) return;
  $('mode').textContent = `${v.mode || '-'}${v.armed ? ', armed' : ''}`;
  if (v.position) $('alt').textContent = `${v.position[2].toFixed(1)} m (${v.relative_altitude_m.toFixed(1)} above home)`;
  if (v.hud) {
    $('airspeed').textContent = `${v.hud.airspeed_mps.toFixed(1)} m/s`;
    $('groundspeed').textContent = `${v.hud.groundspeed_mps.toFixed(1)} m/s`;
    $('course').textContent = `${v.hud.heading_deg} deg`;
  }
  if (v.attitude_rad) {
    const d = (r) => (r * 180 / Math.PI).toFixed(0);
    $('attitude').textContent = `roll ${d(v.attitude_rad.roll)}, pitch ${d(v.attitude_rad.pitch)} deg`;
  }
  if (v.mission) $('item').textContent = v.mission.items === null ? 'no mission' : `${v.mission.item} of ${v.mission.items}`;
}
function say(text, bad) { const a = $('answer'); a.textContent = text; a.className = bad ? 'bad' : ''; }
function addText(text, id) {
  // A long text comes in chunks with one id: the entry grows instead of repeating.
  const first = $('texts').firstChild;
  if (id && first && first.dataset.id === String(id)) { first.textContent = text; return; }
  const li = document.createElement('li'); li.textContent = text; if (id) li.dataset.id = String(id);
  $('texts').prepend(li);
  while ($('texts').children.length > 100) $('texts').lastChild.remove();
}

// --- live data ------------------------------------------------------------------------------
function history(h) {
  state.track = h.track; state.points = h.points; state.plan = h.plan; state.trajectory = h.trajectory; state.decision = h.decision;
}
function listen() {
  const source = new EventSource('/api/events');
  const on = (type, f) => source.addEventListener(type, (ev) => { state.events++; state.lastEventMs = Date.now(); f(JSON.parse(ev.data)); });
  on('history', history);
  state.delays_ms = [];
  on('state', (s) => {
    state.link = s.link; state.vehicle = s.vehicle; state.lastStateT = s.t;
    if (s.sent_ms) { state.delays_ms.push(Date.now() - s.sent_ms); if (state.delays_ms.length > 1000) state.delays_ms.shift(); }
    if (s.vehicle && s.vehicle.position) {
      const last = state.track[state.track.length - 1];
      const p = s.vehicle.position;
      if (!last || Math.hypot(last[0] - p[0], last[1] - p[1]) > 1) state.track.push(p);
      if (state.track.length > 6000) state.track.shift();
    }
    instruments();
  });
  on('point', (e) => { state.points.push(e.at); if (state.points.length > 2000) state.points.shift(); });
  on('beam', (e) => { state.beams.push(e); if (state.beams.length > 12) state.beams.shift(); });
  on('decision', (d) => { state.decision = d; addText(`decision ${d.decision}: ${d.kind}, ${d.sides.length} sides weighed`); });
  on('text', (t) => addText(t.text, t.id));
  on('plan', (p) => { state.plan = p.waypoints; state.trajectory = p.trajectory; });
  on('mission', (m) => { state.lastMission = m; say(m.ok ? 'mission transfer done' : `mission transfer failed: ${m.error}`, !m.ok); });
  on('command', (c) => say(`command ${c.command}: ${c.accepted ? 'accepted' : c.result === null ? 'no answer' : `refused (${c.result})`}`, !c.accepted));
}

async function send(body) {
  try {
    const r = await fetch('/api/request', { method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify(body) });
    const answer = await r.json();
    say(answer.ok ? `${body.op}: sent` : `${body.op}: ${answer.error}`, !answer.ok);
    return answer;
  } catch (e) { say(`${body.op}: ${e.message}`, true); return { ok: false }; }
}
$('plan').onclick = async () => {
  if (!state.goal) { say('click the map to set a goal first', true); return; }
  const body = { op: 'plan', goal: state.goal };
  if (state.start) body.start = state.start;
  if (state.via.length) body.via = state.via;
  const r = await send(body);
  if (r.ok) { state.plan = r.waypoints; state.trajectory = r.trajectory; say(`plan: ${r.waypoints.length} waypoints, ${r.length_m.toFixed(0)} m`); }
};
for (const op of ['upload', 'start', 'pause', 'resume', 'loiter', 'home']) $(op).onclick = () => send({ op });
$('popup').onclick = async () => {
  const r = await send({ op: 'popup', ahead_m: 250, size_m: 20, height_m: 120 });
  if (r.ok) state.popups.push({ at: r.at, size_m: 20, height_m: 120 });
};
$('clear').onclick = () => { state.via = []; state.start = null; say('waypoints and start cleared'); };

// The terrain's height under a point, from the view's nearest post (for drawing only).
function groundAt(n, e) {
  const tv = state.world.terrain_view;
  if (!tv || tv.type !== 'grid') return tv && tv.height_m ? tv.height_m : 0;
  const r = Math.min(tv.rows - 1, Math.max(0, Math.round((n - tv.north_min_m) / tv.step_m)));
  const c = Math.min(tv.cols - 1, Math.max(0, Math.round((e - tv.east_min_m) / tv.step_m)));
  return tv.heights_m[r * tv.cols + c];
}

function frame() { draw2d(); draw3d(); requestAnimationFrame(frame); }

(async () => {
  state.world = await (await fetch('/api/world')).json();
  fitView();
  makeTerrainImage();
  await init3d();
  listen();
  requestAnimationFrame(frame);
  document.body.dataset.ready = 'yes';
})();
