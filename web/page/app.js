// The explorer's page: controls ↔ view state, the engine's workers, the figures, files and the
// link. Every collision runs in a worker (the engine in WebAssembly), split over as many workers
// as the machine has cores (up to 4), so the page stays responsive while a sweep runs.
/* global uPlot */
'use strict';

(function () {
  const S = Pendular.state;
  const $ = (id) => document.getElementById(id);

  // ---- the engine's workers -------------------------------------------------------------------
  // A Blob worker from the source that engine-source.js holds: a page opened from file:// can
  // start no worker from a file.
  const workerUrl = URL.createObjectURL(new Blob([self.PENDULAR_WORKER_SOURCE], { type: 'text/javascript' }));
  const workerCount = Math.max(1, Math.min(4, navigator.hardwareConcurrency || 2));
  const workers = [];
  let nextId = 1;
  const waiting = new Map();
  for (let k = 0; k < workerCount; ++k) {
    const w = new Worker(workerUrl);
    w.onmessage = (event) => {
      const { id, reply, ms } = event.data;
      const done = waiting.get(id);
      waiting.delete(id);
      if (done) done({ ...reply, workerMs: ms });
    };
    w.onerror = (event) => showError(`The engine's worker failed: ${event.message}`);
    workers.push(w);
  }
  function ask(worker, kind, request) {
    const id = nextId++;
    return new Promise((resolve) => {
      waiting.set(id, resolve);
      worker.postMessage({ id, kind, request });
    });
  }

  // ---- state ----------------------------------------------------------------------------------
  const presets = new Map();  // case file → {name, values}
  let optionInfo = new Map(); // key → {unit, valid, choices, help}
  let view = null;            // {caseFile, values, models, composed, stokes}
  let lastSweep = null;       // {stokes, models, points}
  let measured = [];

  function showError(message) {
    $('error').textContent = message;
    $('error').hidden = !message;
  }

  function presetOf(file) {
    return presets.get(file) || presets.values().next().value;
  }

  function caseId(file) {
    return file.replace(/^stokes-cradle-|\.toml$/g, '');
  }

  // ---- controls -------------------------------------------------------------------------------
  function shownText(control) {
    const v = S.fromSi(view.values[control.keys[0]], control.factor);
    return Number(v.toPrecision(6)).toString();
  }

  function buildParameterControls() {
    const box = $('parameters');
    for (const c of S.CONTROLS) {
      const info = optionInfo.get(c.keys[0]) || {};
      const row = document.createElement('div');
      row.className = 'parameter';
      const slider = `${c.id}-slider`;
      const field = `${c.id}-value`;
      row.innerHTML =
        `<label for="${slider}" id="${c.id}-label">${c.label} <span class="unit">(${c.unit})</span></label>` +
        `<input type="range" id="${slider}" min="0" max="1000" step="1" aria-describedby="${c.id}-help">` +
        `<input type="number" id="${field}" step="any" inputmode="decimal" aria-labelledby="${c.id}-label">` +
        `<small id="${c.id}-help" class="note" title="${info.help || ''}">${c.keys.join(', ')}; valid ${info.valid || ''}</small>`;
      box.appendChild(row);
      $(slider).addEventListener('input', () => {
        const v = S.toSi(S.sliderValue(c, Number($(slider).value)), c.factor);
        for (const key of c.keys) view.values[key] = v;
        $(field).value = shownText(c);
        changed();
      });
      $(field).addEventListener('change', () => {
        const shown = Number($(field).value);
        if ($(field).value.trim() === '' || !Number.isFinite(shown)) {
          showError(`${c.label}: '${$(field).value}' is not a number`);
          return;
        }
        for (const key of c.keys) view.values[key] = S.toSi(shown, c.factor);
        $(slider).value = S.sliderPosition(c, shown);
        changed();
      });
    }
  }

  function buildModelControls() {
    const box = $('preset-models');
    for (const m of S.PRESET_MODELS) {
      const label = document.createElement('label');
      label.className = 'model';
      label.innerHTML = `<input type="checkbox" id="model-${m}" value="${m}"><span class="swatch" style="background:${Pendular.plot.colourOf(m)}"></span>${m}`;
      box.appendChild(label);
      label.querySelector('input').addEventListener('change', (e) => {
        view.models = S.PRESET_MODELS.filter((p) => (p === m ? e.target.checked : view.models.includes(p)));
        changed();
      });
    }
    const parts = $('composed-parts');
    for (const slot of S.SLOTS) {
      const info = optionInfo.get(`model.${slot}`) || {};
      const choices = (info.choices || []).filter((c) => !['true', 'false', 'default'].includes(c));
      const row = document.createElement('div');
      row.className = 'slot';
      row.innerHTML = `<label for="part-${slot}">${slot.replace('_', ' ')}</label><select id="part-${slot}">${choices.map((c) => `<option value="${c}">${c}</option>`).join('')}</select>`;
      parts.appendChild(row);
      row.querySelector('select').addEventListener('change', (e) => {
        view.composed[slot] = e.target.value;
        changed();
      });
    }
    $('composed-on').addEventListener('change', (e) => {
      view.composed.on = e.target.checked;
      changed();
    });
  }

  /// Puts the view's values into every control.
  function showView() {
    $('case').value = view.caseFile;
    for (const c of S.CONTROLS) {
      const shown = S.fromSi(view.values[c.keys[0]], c.factor);
      $(`${c.id}-slider`).value = S.sliderPosition(c, shown);
      $(`${c.id}-value`).value = shownText(c);
    }
    for (const m of S.PRESET_MODELS) $(`model-${m}`).checked = view.models.includes(m);
    $('composed-on').checked = view.composed.on;
    for (const slot of S.SLOTS) $(`part-${slot}`).value = view.composed[slot];
    $('composed-parts').classList.toggle('off', !view.composed.on);
    $('st-min').value = view.stokes.min;
    $('st-max').value = view.stokes.max;
    $('st-count').value = view.stokes.count;
  }

  function freshView(file) {
    const p = presetOf(file);
    return { caseFile: file, values: { ...p.values }, models: [...S.PRESET_MODELS], composed: { on: false, ...S.DEFAULT_PARTS }, stokes: { ...S.DEFAULT_STOKES } };
  }

  /// The view a link asks for, on top of its preset.
  function viewFromHash(hash) {
    const asked = S.fromHash(hash);
    const file = [...presets.keys()].find((f) => caseId(f) === asked.caseId) || [...presets.keys()][0];
    const v = freshView(file);
    for (const [key, value] of Object.entries(asked.values)) if (key in v.values) v.values[key] = value;
    if (asked.models) v.models = asked.models;
    if (asked.parts) v.composed = { on: true, ...asked.parts };
    if (asked.stokes) v.stokes = asked.stokes;
    return v;
  }

  function changed() {
    $('composed-parts').classList.toggle('off', !view.composed.on);
    history.replaceState(null, '', S.toHash(view, presetOf(view.caseFile).values));
    if (!$('export-section').hidden) showExport();
    schedule();
  }

  // ---- the sweep ------------------------------------------------------------------------------
  let running = false;
  let pending = false;
  let generation = 0;

  function schedule() {
    pending = true;
    document.body.dataset.sweep = 'running';
    if (!running) runSweep();
  }

  async function runSweep() {
    running = true;
    while (pending) {
      pending = false;
      const models = S.sweptModels(view);
      if (!models.length) {
        showError('Choose at least one model.');
        continue;
      }
      const request = { toml: S.caseToml(view), name: presetOf(view.caseFile).name, models, stokes: { ...view.stokes } };
      $('status').textContent = 'Computing…';
      const started = performance.now();
      const replies = await Promise.all(workers.map((w, part) => ask(w, 'sweep', { ...request, part, parts: workers.length })));
      const ms = performance.now() - started;
      if (pending) continue;  // superseded while it ran: draw only the latest
      const failed = replies.find((r) => r.error);
      ++generation;
      if (failed) {
        self.pendularLastSweep = { error: failed.error, generation };
        showError(failed.error);
        document.body.dataset.sweep = pending ? 'running' : 'error';
        document.body.dataset.generation = String(generation);
        $('status').textContent = 'The case cannot be run; see the message below.';
        continue;
      }
      showError('');
      // Worker k holds jobs k, k + n, ...: back into job order (models, then points).
      const total = replies.reduce((n, r) => n + r.points.length, 0);
      const points = new Array(total);
      for (let j = 0; j < total; ++j) points[j] = replies[j % replies.length].points[Math.floor(j / replies.length)];
      lastSweep = { models, points, count: view.stokes.count, ms, request };
      self.pendularLastSweep = { ms, collisions: total, workers: workers.length, generation, points };
      draw();
      $('status').textContent = `${total} collisions in ${Math.round(ms)} ms on ${workers.length} worker${workers.length > 1 ? 's' : ''}.`;
      document.body.dataset.sweep = pending ? 'running' : 'done';
      document.body.dataset.generation = String(generation);
    }
    running = false;
  }

  let curves = null;
  let trajectory = null;

  function labelOf(model) {
    return model.includes('+') ? `composed: ${model}` : model;
  }

  function draw() {
    if (!lastSweep) return;
    const { models, points, count } = lastSweep;
    const stokes = points.slice(0, count).map((p) => p.target_stokes);
    const e = (m) => points.slice(m * count, (m + 1) * count).map((p) => (p.outcome === 'undecided' ? null : p.restitution));
    curves.setMeasured(measured);
    curves.update(stokes, models.map((model, m) => ({ model, label: labelOf(model), legend: model.includes('+') ? 'composition' : model, e: e(m) })));
    // The table and the pick lists follow the figure.
    const head = `<thead><tr><th scope="col">St</th>${models.map((m) => `<th scope="col">e, ${labelOf(m)}</th>`).join('')}</tr></thead>`;
    const rows = stokes.map((st, k) => `<tr><th scope="row">${st.toPrecision(4)}</th>${models.map((m, i) => {
      const p = points[i * count + k];
      return `<td>${p.outcome === 'undecided' ? 'undecided' : p.restitution.toFixed(4)}</td>`;
    }).join('')}</tr>`);
    $('table').innerHTML = `${head}<tbody>${rows.join('')}</tbody>`;
    const keepModel = $('pick-model').value;
    const keepStokes = $('pick-stokes').value;
    $('pick-model').innerHTML = models.map((m) => `<option value="${m}">${labelOf(m)}</option>`).join('');
    $('pick-stokes').innerHTML = stokes.map((st, k) => `<option value="${k}">${st.toPrecision(4)}</option>`).join('');
    if (models.includes(keepModel)) $('pick-model').value = keepModel;
    if (keepStokes && Number(keepStokes) < stokes.length) $('pick-stokes').value = keepStokes;
  }

  async function showCollision(model, stokes) {
    const request = { ...lastSweep.request, model, stokes };
    $('trajectory-summary').textContent = `Computing ${labelOf(model)} at St = ${stokes.toPrecision(4)}…`;
    const r = await ask(workers[0], 'collide', request);
    if (r.error) {
      $('trajectory-summary').textContent = r.error;
      return;
    }
    const p = r.point;
    $('trajectory-summary').textContent =
      `${labelOf(model)} at St = ${stokes.toPrecision(4)} (impact speed ${(p.speed * 1e3).toPrecision(4)} mm/s): ` +
      `${p.outcome}, e = ${p.restitution.toFixed(4)}; thinnest gap ${(r.min_gap * 1e6).toPrecision(3)} µm` +
      `${r.contact_time > 0 ? `, solid contact for ${(r.contact_time * 1e6).toPrecision(3)} µs` : ''}; ${p.steps} steps.`;
    trajectory.show(r.trajectory, model);
    document.body.dataset.trajectory = `${model}@${stokes}`;
  }

  // ---- files and links ------------------------------------------------------------------------
  function showExport() {
    const file = `${presetOf(view.caseFile).name}.toml`;
    const text = S.caseToml(view, file);
    $('toml').textContent = text;
    $('command').textContent = S.commandLine(view, file);
    const link = $('download');
    if (link.href.startsWith('blob:')) URL.revokeObjectURL(link.href);
    link.href = URL.createObjectURL(new Blob([text], { type: 'application/toml' }));
    link.download = file;
    $('export-section').hidden = false;
  }

  async function readMeasurements(file) {
    try {
      measured = S.parseMeasurements(await file.text(), file.name);
      $('measured-status').textContent = `${measured.length} measured points from ${file.name}.`;
      showError('');
    } catch (e) {
      showError(e.message);
      return;
    }
    draw();
    document.body.dataset.measured = String(measured.length);
  }

  function wireFiles() {
    $('measurements').addEventListener('change', (e) => e.target.files[0] && readMeasurements(e.target.files[0]));
    document.addEventListener('dragover', (e) => {
      e.preventDefault();
      $('drop-hint').hidden = false;
    });
    document.addEventListener('dragleave', (e) => {
      if (e.relatedTarget === null) $('drop-hint').hidden = true;
    });
    document.addEventListener('drop', (e) => {
      e.preventDefault();
      $('drop-hint').hidden = true;
      const file = e.dataTransfer && e.dataTransfer.files[0];
      if (file) readMeasurements(file);
    });
    $('export').addEventListener('click', showExport);
    $('copy-link').addEventListener('click', async () => {
      try {
        await navigator.clipboard.writeText(location.href);
        $('status').textContent = 'The link is copied.';
      } catch {
        $('status').textContent = `The link (the address bar holds it too): ${location.href}`;
      }
    });
  }

  // ---- start ----------------------------------------------------------------------------------
  async function start() {
    const info = await ask(workers[0], 'options', {});
    optionInfo = new Map(info.options.map((o) => [o.key, o]));
    $('version').textContent = info.version;
    for (const c of self.PENDULAR_CASES) {
      const r = await ask(workers[0], 'describe', { toml: c.toml, name: c.file.replace(/\.toml$/, '') });
      if (r.error) throw new Error(`${c.file}: ${r.error}`);
      const values = S.valuesFromConfig(r.config);
      presets.set(c.file, { name: values.name, values });
    }
    $('case').innerHTML = [...presets.keys()].map((f) => {
      const v = presets.get(f).values;
      const material = f.includes('-cs-') ? 'chrome steel' : 'stainless steel';
      return `<option value="${f}">${material}, ${Math.round(v['liquid.viscosity'] * 1000)} cP, film ${(v['sphere2.film_thickness'] * 1e3).toFixed(2)} mm</option>`;
    }).join('');
    buildParameterControls();
    buildModelControls();
    curves = Pendular.plot.createCurves($('curves'), (model, st) => showCollision(model, st));
    self.pendularCurves = curves;  // for the browser test: where each point is drawn
    trajectory = Pendular.plot.createTrajectory($('trajectory'));
    view = location.hash.length > 1 ? viewFromHash(location.hash) : freshView('stokes-cradle-ss-3000cp.toml');
    showView();
    $('case').addEventListener('change', () => {
      const keep = view;
      view = freshView($('case').value);
      view.models = keep.models;
      view.composed = keep.composed;
      view.stokes = keep.stokes;
      showView();
      changed();
    });
    $('reset').addEventListener('click', () => {
      view = freshView(view.caseFile);
      showView();
      changed();
    });
    for (const [id, key] of [['st-min', 'min'], ['st-max', 'max'], ['st-count', 'count']]) {
      $(id).addEventListener('change', () => {
        view.stokes[key] = Number($(id).value);
        changed();
      });
    }
    $('pick-show').addEventListener('click', () => {
      if (!lastSweep) return;
      const k = Number($('pick-stokes').value);
      showCollision($('pick-model').value, lastSweep.points[k].target_stokes);
    });
    wireFiles();
    changed();
  }

  start().catch((e) => {
    showError(`The explorer could not start: ${e.message}`);
    document.body.dataset.sweep = 'error';
  });
})();
