// molecube-evo's dashboard page: the run's status from the event stream
// (/api/events), its generations, operators and workers from the JSON API,
// and a 3D replay (three.js) of any generation's best. docs/dashboard.md.
'use strict';

const state = { runs: [], selected: 0, generations: {}, chart: null, replay: null };
const colours = ['#1f77b4', '#d62728', '#2ca02c', '#9467bd', '#ff7f0e', '#8c564b', '#e377c2'];

function $(id) { return document.getElementById(id); }

function number(value, digits) {
  if (value === null || value === undefined) return '–';
  return typeof value === 'number' ? value.toFixed(digits) : String(value);
}

function duration(seconds) {
  if (seconds === null || seconds === undefined) return '–';
  const s = Math.round(seconds);
  if (s < 60) return s + ' s';
  if (s < 3600) return Math.floor(s / 60) + ' min ' + (s % 60) + ' s';
  return Math.floor(s / 3600) + ' h ' + Math.floor((s % 3600) / 60) + ' min';
}

async function getJson(path) {
  const response = await fetch(path, { cache: 'no-store' });
  const body = await response.json();
  if (!response.ok) throw new Error(body.error || response.statusText);
  return body;
}

function cell(row, text) {
  const td = document.createElement('td');
  td.textContent = text;
  row.appendChild(td);
  return td;
}

function fillTable(id, rows, columns) {
  const body = $(id).querySelector('tbody');
  body.replaceChildren();
  for (const r of rows) {
    const tr = document.createElement('tr');
    for (const c of columns) cell(tr, c(r));
    body.appendChild(tr);
  }
  return body;
}

// --- status -----------------------------------------------------------------

function showRuns() {
  $('runs-section').hidden = state.runs.length < 2;
  const body = fillTable('runs', state.runs, [
    r => r.run_dir, r => r.experiment || r.error, r => r.state || '–',
    r => r.generation === undefined ? '–' : r.generation + ' / ' + r.generations_planned,
    r => number(r.best_fitness, 3),
    r => r.state === 'running' ? number(r.evaluations_per_second, 1) : '–',
    r => r.state === 'running' ? duration(r.eta_seconds) : '–']);
  [...body.children].forEach((tr, i) => {
    tr.classList.add('clickable');
    tr.classList.toggle('selected', i === state.selected);
    tr.style.color = colours[i % colours.length];
    tr.onclick = () => { state.selected = i; refreshAll(); };
  });
}

function showStatus(s) {
  $('experiment').textContent = s.experiment + '  (' + s.run_id + ')';
  $('state').textContent = s.state;
  let generation = s.generation + ' / ' + s.generations_planned;
  if (s.in_progress && s.state === 'running' && s.in_progress.total > 0)
    generation += '  (generation ' + s.in_progress.generation + ': ' + s.in_progress.done + ' of ' +
                  s.in_progress.total + ' simulations)';
  $('generation').textContent = generation;
  $('evaluations').textContent = s.evaluations;
  $('best-fitness').textContent = number(s.best_fitness, 3);
  $('rate').textContent = s.evaluations_per_second === undefined ? '–' : number(s.evaluations_per_second, 1);
  $('eta').textContent = s.state === 'running' ? duration(s.eta_seconds) : '–';
  $('worker-count').textContent = s.workers;
  $('replay-generation').max = Math.max(0, s.generation - 1);
}

// A live campaign's own figures (/api/campaign, and its events).
function showCampaign(c) {
  $('campaign-section').hidden = false;
  $('campaign-state').textContent = c.state;
  $('campaign-runs').textContent = c.runs_done + ' of ' + c.runs_total + '  (' + c.runs_running + ' running)';
  $('campaign-rate').textContent = number(c.simulations_per_second, 1);
  $('campaign-eta').textContent = c.state === 'running' ? duration(c.eta_seconds) : '–';
  $('campaign-workers').textContent = c.workers;
}

async function onStatuses(runs) {
  const before = state.runs.map(r => r.generation);
  state.runs = runs;
  showRuns();
  const selected = runs[state.selected];
  if (!selected || selected.error) return;
  showStatus(selected);
  const changed = runs.some((r, i) => r.generation !== before[i]);
  if (changed) await refreshCurves();
  if (changed || selected.state === 'running') await refreshTables();
}

// --- curves -----------------------------------------------------------------

async function refreshCurves() {
  await Promise.all(state.runs.map(async (r, i) => {
    if (!r.error) state.generations[i] = await getJson('/api/runs/' + i + '/generations');
  }));
  drawChart();
}

function drawChart() {
  const rows = state.generations[state.selected] || [];
  const line = (label, key, colour, dash) => ({
    label, data: rows.map(g => ({ x: g.generation, y: g[key] })), borderColor: colour,
    backgroundColor: colour, borderDash: dash || [], pointRadius: 0, borderWidth: 2, tension: 0 });
  const datasets = [line('best', 'best', '#1f77b4'), line('mean', 'mean', '#2ca02c', [6, 3]),
                    line('median', 'median', '#ff7f0e', [2, 2])];
  // Other runs: their best, overlaid.
  state.runs.forEach((r, i) => {
    if (i === state.selected || !state.generations[i]) return;
    datasets.push({ label: 'best, ' + r.run_id, borderColor: colours[i % colours.length],
                    backgroundColor: colours[i % colours.length],
                    data: state.generations[i].map(g => ({ x: g.generation, y: g.best })),
                    pointRadius: 0, borderWidth: 1.5, tension: 0 });
  });
  if (state.chart) {
    state.chart.data.datasets = datasets;
    state.chart.update('none');
    return;
  }
  state.chart = new Chart($('fitness-chart'), {
    type: 'line', data: { datasets },
    options: { animation: false, maintainAspectRatio: false, parsing: false,
               scales: { x: { type: 'linear', title: { display: true, text: 'generation' },
                              ticks: { precision: 0 } },
                         y: { title: { display: true, text: 'fitness' } } } } });
}

// --- tables -----------------------------------------------------------------

async function refreshTables() {
  const base = '/api/runs/' + state.selected;
  const [operators, workers] = await Promise.all([getJson(base + '/operators'), getJson(base + '/workers')]);
  fillTable('operators', operators, [
    o => o.operator, o => o.applied, o => o.fallbacks, o => o.kept,
    o => o.applied - o.fallbacks > 0 ? (100 * o.kept / (o.applied - o.fallbacks)).toFixed(1) + '%' : '–']);
  fillTable('workers', workers, [
    w => w.worker_id, w => w.host, w => w.threads, w => w.tasks_done, w => w.lost, w => w.strikes,
    w => w.state]);
  $('workers-note').textContent = workers.length ? '' :
    (state.selected === 0 && state.runs[0] && state.runs[0].in_progress ? 'no worker yet'
                                                                         : 'workers are shown while the master runs');
}

async function refreshAll() {
  showRuns();
  const s = state.runs[state.selected];
  if (s && !s.error) showStatus(s);
  drawChart();
  await refreshTables();
  const config = await getJson('/api/runs/' + state.selected + '/config');
  $('config').textContent = config.text;
  const images = await getJson('/api/runs/' + state.selected + '/images');
  $('images-section').hidden = images.length === 0;
  $('images').replaceChildren(...images.map(name => {
    const figure = document.createElement('figure');
    const img = document.createElement('img');
    img.src = '/api/runs/' + state.selected + '/images/' + name;
    img.alt = name;
    const caption = document.createElement('figcaption');
    caption.textContent = name.replace('.png', '');
    figure.append(img, caption);
    return figure;
  }));
}

// --- replay -----------------------------------------------------------------

function buildScene(replay) {
  const container = $('replay');
  container.replaceChildren();
  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio);
  renderer.setSize(container.clientWidth, container.clientHeight);
  renderer.setClearColor(0xf4f4ef);
  container.appendChild(renderer.domElement);
  const scene = new THREE.Scene();
  scene.add(new THREE.AmbientLight(0xffffff, 0.55));
  const sun = new THREE.DirectionalLight(0xffffff, 0.7);
  sun.position.set(1, -2, 3);
  scene.add(sun);
  const size = replay.module_size_m;
  const task = replay.scene || {};
  const m = replay.pose_unit_m;
  // Everything the simulation placed goes into `world`, in the simulation's
  // coordinates, turned upright as molecube-view turns it
  // (viewer/upright_frame.h): the simulator tilts gravity, not the ground,
  // so only this shows a tilted trial's ground as the slope it is. The
  // lights and the camera stay in the upright frame. A replay cached before
  // the turn was written has none: drawn as it was, flat.
  const world = new THREE.Group();
  const upright = replay.upright_from_world;
  if (upright) {
    world.quaternion.set(...upright.quaternion);
    world.position.set(...upright.translation_m);
  }
  world.updateMatrixWorld();
  scene.add(world);
  // The drawn ground's slope, for the page's tests (tests/browser).
  const up = new THREE.Vector3(0, 0, 1);
  const groundNormal = up.clone().applyQuaternion(world.quaternion);
  container.dataset.groundTiltDeg = String(groundNormal.angleTo(up) * 180 / Math.PI);
  if (task.terrain) {
    world.add(terrainMesh(task.terrain, m));
  } else {
    const grid = new THREE.GridHelper(80 * size, 80, 0x999999, 0xcccccc);
    grid.rotation.x = Math.PI / 2;  // the simulation's z is up
    world.add(grid);
  }
  const boxes = (task.box_sizes || []).map(s => {
    const box = new THREE.Mesh(new THREE.BoxGeometry(s[0] * m, s[1] * m, s[2] * m),
                               new THREE.MeshLambertMaterial({ color: 0xb07a48 }));
    world.add(box);
    return box;
  });
  // BUILD's goal slots: green ghost cubes, shown once the task has begun.
  const slots = (task.slots || []).map(slot => {
    const [w, d, h] = slot.size.map(v => v * m);
    const ghost = new THREE.Mesh(new THREE.BoxGeometry(w, d, h), new THREE.MeshLambertMaterial(
      { color: 0x5ac85a, transparent: true, opacity: 0.25, depthWrite: false }));
    ghost.add(new THREE.LineSegments(new THREE.EdgesGeometry(ghost.geometry),
                                     new THREE.LineBasicMaterial({ color: 0x289628 })));
    const p = slot.pose, u = replay.quaternion_unit;
    ghost.position.set(p[0] * m, p[1] * m, p[2] * m);
    ghost.quaternion.set(p[3] * u, p[4] * u, p[5] * u, p[6] * u);
    ghost.visible = false;
    world.add(ghost);
    return ghost;
  });
  if (task.marker) {
    const pole = new THREE.Mesh(new THREE.CylinderGeometry(0.05 * size, 0.05 * size, 3 * size, 12),
                                new THREE.MeshLambertMaterial({ color: 0xd21e28 }));
    pole.rotation.x = Math.PI / 2;  // along z
    pole.position.set(task.marker[0] * m, task.marker[1] * m, task.marker[2] * m + 1.5 * size);
    world.add(pole);
  }
  const groups = [];
  for (let g = 0; g < replay.groups; ++g) {
    const group = new THREE.Group();
    group.matrixAutoUpdate = true;
    world.add(group);
    groups.push(group);
  }
  for (const part of replay.parts) {
    const geometry = new THREE.BufferGeometry();
    const positions = Float32Array.from(part.positions, v => v * replay.position_unit_m);
    geometry.setAttribute('position', new THREE.Float32BufferAttribute(positions, 3));
    geometry.computeVertexNormals();
    const [r, g, b] = part.colour;
    const material = new THREE.MeshLambertMaterial({ color: new THREE.Color(r / 255, g / 255, b / 255) });
    groups[part.group].add(new THREE.Mesh(geometry, material));
  }
  // With connectors: each face that is ever welded, a green square on its
  // group or box, shown while its weld holds.
  const welded = (replay.connector_faces || []).map(face => {
    const geometry = new THREE.BufferGeometry();
    const c = face.corners.map(v => v * replay.position_unit_m);
    const quad = [0, 1, 2, 0, 2, 3].flatMap(i => c.slice(3 * i, 3 * i + 3));
    geometry.setAttribute('position', new THREE.Float32BufferAttribute(quad, 3));
    const square = new THREE.Mesh(geometry, new THREE.MeshBasicMaterial(
      { color: 0x46c83c, side: THREE.DoubleSide }));
    square.visible = false;
    (face.group !== undefined ? groups[face.group] : boxes[face.box]).add(square);
    return square;
  });
  const camera = new THREE.PerspectiveCamera(40, container.clientWidth / container.clientHeight, 0.01, 100);
  camera.up.set(0, 0, 1);
  return { renderer, scene, world, camera, groups, boxes, slots, size, welded };
}

// A task's terrain (replay.scene.terrain): its heights on a square grid.
function terrainMesh(t, m) {
  const n = t.side, positions = [], index = [];
  for (let j = 0; j < n; ++j)
    for (let i = 0; i < n; ++i)
      positions.push((t.x0 + i * t.step) * m, (t.y0 + j * t.step) * m, t.heights[j * n + i] * m);
  for (let j = 0; j + 1 < n; ++j)
    for (let i = 0; i + 1 < n; ++i) {
      const a = j * n + i;
      index.push(a, a + 1, a + n + 1, a, a + n + 1, a + n);
    }
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.Float32BufferAttribute(positions, 3));
  geometry.setIndex(index);
  geometry.computeVertexNormals();
  return new THREE.Mesh(geometry, new THREE.MeshLambertMaterial({ color: 0xd8d2b8 }));
}

function showFrame(view, replay, index) {
  const frame = replay.frames[index];
  const m = replay.pose_unit_m, u = replay.quaternion_unit;
  frame.poses.forEach((p, g) => {
    view.groups[g].position.set(p[0] * m, p[1] * m, p[2] * m);
    view.groups[g].quaternion.set(p[3] * u, p[4] * u, p[5] * u, p[6] * u);
  });
  // A task's box comes once the creature has settled.
  view.boxes.forEach((box, b) => { box.visible = b < (frame.boxes || []).length; });
  (frame.boxes || []).forEach((p, b) => {
    view.boxes[b].position.set(p[0] * m, p[1] * m, p[2] * m);
    view.boxes[b].quaternion.set(p[3] * u, p[4] * u, p[5] * u, p[6] * u);
  });
  // A block the task counts as placed turns green; the slots show from
  // the end of the rest phase, when the task places its scene.
  const placed = new Set(frame.placed || []);
  view.boxes.forEach((box, b) => box.material.color.setHex(placed.has(b) ? 0x46b446 : 0xb07a48));
  view.slots.forEach(ghost => { ghost.visible = frame.placed !== undefined && frame.t > replay.rest_seconds; });
  const shown = new Set(frame.welded || []);
  view.welded.forEach((square, i) => { square.visible = shown.has(i); });
  $('replay').dataset.welded = String(shown.size);
  $('replay-stage').textContent = frame.stage ? 'stage: ' + frame.stage : '';
  const cursor = $('replay-timeline').querySelector('.cursor');
  if (cursor) {
    const motion = frame.t - replay.rest_seconds;
    cursor.style.left = (100 * Math.min(1, Math.max(0, motion / replay.motion_seconds))) + '%';
  }
  const com = view.world.localToWorld(new THREE.Vector3(...frame.com.map(v => v * m)));
  view.camera.position.set(com.x + 8 * view.size, com.y - 10 * view.size, com.z + 6 * view.size);
  view.camera.lookAt(com);
  view.renderer.render(view.scene, view.camera);
}

// With connectors: the motion phase as a bar, with a mark at each capture,
// release and break of the replayed trial, and a cursor at the frame's time.
function showTimeline(replay) {
  const timeline = $('replay-timeline');
  timeline.replaceChildren();
  timeline.hidden = !replay.motion_seconds;
  if (timeline.hidden) return;
  for (const w of (replay.welds || []).filter(w => w.trial === replay.trial)) {
    const mark = document.createElement('span');
    mark.className = w.cause;
    mark.title = w.cause + ' at ' + w.time_s.toFixed(2) + ' s';
    mark.style.left = (100 * w.time_s / replay.motion_seconds) + '%';
    timeline.appendChild(mark);
  }
  const cursor = document.createElement('span');
  cursor.className = 'cursor';
  timeline.appendChild(cursor);
}

async function playReplay() {
  const generation = Number($('replay-generation').value);
  $('replay-info').textContent = 'recording generation ' + generation + '…';
  let replay;
  try {
    replay = await getJson('/api/runs/' + state.selected + '/replay/' + generation);
  } catch (e) {
    $('replay-info').textContent = e.message;
    return;
  }
  if (state.replay) cancelAnimationFrame(state.replay.request);
  const view = buildScene(replay);
  const verdict = replay.matches_stored ? 'equal bit for bit' : 'DIFFERENT';
  $('replay-info').textContent =
    'generation ' + generation + "'s best: replayed fitness " + replay.evaluation_fitness +
    ' over ' + replay.trials + ' trial(s) (' + replay.aggregate + '), stored ' + replay.stored_fitness +
    ': ' + verdict + '; shown: trial 0, fitness ' + replay.fitness.toFixed(3) +
    (replay.upright_from_world && replay.upright_from_world.ground_tilt_deg > 0
      ? ', on a ' + replay.upright_from_world.ground_tilt_deg.toFixed(2) + '° slope' : '');
  $('replay').dataset.matches = String(replay.matches_stored);
  // What the replay holds for the page's tests (tests/browser): frames with
  // a welded face, frames with a stage.
  $('replay').dataset.weldedFrames = String(replay.frames.filter(f => (f.welded || []).length).length);
  $('replay').dataset.stageFrames = String(replay.frames.filter(f => f.stage).length);
  // BUILD's: its goal slots, and the frames with a block placed.
  $('replay').dataset.slots = String((replay.scene.slots || []).length);
  $('replay').dataset.placedFrames = String(replay.frames.filter(f => (f.placed || []).length).length);
  showTimeline(replay);
  const seconds = replay.frames.length ? replay.frames[replay.frames.length - 1].t : 0;
  const start = performance.now();
  const step = () => {
    const t = ((performance.now() - start) / 1000) % Math.max(seconds, 1e-3);
    const index = Math.min(replay.frames.length - 1,
                           Math.max(0, Math.round(t / (replay.time_step_s * replay.frame_every_steps)) - 1));
    showFrame(view, replay, index);
    state.replay.request = requestAnimationFrame(step);
  };
  state.replay = { request: requestAnimationFrame(step) };
  $('replay').dataset.rendered = 'true';
}

// --- events -----------------------------------------------------------------

function connect() {
  const events = new EventSource('/api/events');
  events.addEventListener('status', e => {
    $('connection').textContent = 'live';
    $('connection').classList.add('live');
    onStatuses(JSON.parse(e.data)).catch(err => { $('connection').textContent = err.message; });
  });
  events.addEventListener('campaign', e => showCampaign(JSON.parse(e.data)));
  events.onerror = () => {
    $('connection').textContent = 'disconnected: retrying';
    $('connection').classList.remove('live');
  };
}

async function main() {
  $('replay-button').onclick = playReplay;
  try {
    state.runs = await getJson('/api/runs');
    const campaign = await getJson('/api/campaign');
    if (campaign) showCampaign(campaign);
    await refreshCurves();
    await refreshAll();
    const s = state.runs[0];
    if (s && s.generation > 0) {
      $('replay-generation').value = s.generation - 1;
      await playReplay();
    }
  } catch (e) {
    $('connection').textContent = e.message;
  }
  connect();
}

main();
