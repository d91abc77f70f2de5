// The explorer's state and what is made from it, without the page: the case's keys and values,
// the TOML file the CLI runs, the link that restores the view, and measured points read from
// `pendular analyze`'s measurements.csv. Classic script (a page opened from file:// cannot load
// modules): everything hangs off `Pendular.state`.
'use strict';
var Pendular = globalThis.Pendular || (globalThis.Pendular = {});

Pendular.state = (function () {
  /// The keys of a Stokes' cradle case, in file order: what the shipped cases set, and so what
  /// an exported case sets (every other key keeps its default in the page and in the CLI alike).
  const CASE_KEYS = [
    ['', ['name']],
    ['sphere1', ['radius', 'density', 'youngs_modulus', 'poisson_ratio', 'film_thickness', 'speed']],
    ['sphere2', ['radius', 'density', 'youngs_modulus', 'poisson_ratio', 'film_thickness']],
    ['contact', ['model', 'restitution']],
    ['model', ['name', 'glass_transition_pressure', 'min_gap_ratio', 'min_separation_ratio',
      'max_separation_ratio']],
    ['liquid', ['viscosity', 'surface_tension', 'contact_angle']],
    ['run', ['time_step', 'max_time']],
  ];

  /// The page's sliders: the paper's parameters. `keys` are set together (both spheres' radius);
  /// `factor` turns SI into the unit shown; a slider spans [min, max] in shown units, on a log
  /// scale where `log`; typed values may go anywhere the key's valid range allows.
  const CONTROLS = [
    { id: 'radius', label: 'Sphere radius (both)', keys: ['sphere1.radius', 'sphere2.radius'], unit: 'mm', factor: 1e3, min: 1, max: 50, log: true },
    { id: 'density', label: 'Solid density (both)', keys: ['sphere1.density', 'sphere2.density'], unit: 'kg/m³', factor: 1, min: 1000, max: 20000, log: false },
    { id: 'restitution', label: 'Dry restitution e_dry', keys: ['contact.restitution'], unit: '–', factor: 1, min: 0.05, max: 1, log: false },
    { id: 'film1', label: 'Film on sphere 1 (striker)', keys: ['sphere1.film_thickness'], unit: 'mm', factor: 1e3, min: 0, max: 1, log: false },
    { id: 'film2', label: 'Film on sphere 2 (target)', keys: ['sphere2.film_thickness'], unit: 'mm', factor: 1e3, min: 0, max: 1, log: false },
    { id: 'viscosity', label: 'Viscosity μ', keys: ['liquid.viscosity'], unit: 'Pa s', factor: 1, min: 0.01, max: 100, log: true },
    { id: 'surface_tension', label: 'Surface tension γ', keys: ['liquid.surface_tension'], unit: 'N/m', factor: 1, min: 0, max: 0.1, log: false },
    { id: 'min_gap_ratio', label: 'Rebound gap h_min/H (fixed-gap, davis-og)', keys: ['model.min_gap_ratio'], unit: '–', factor: 1, min: 0.01, max: 0.95, log: true },
    { id: 'glass_transition_pressure', label: 'Glass-transition pressure P_GT (davis-pgt)', keys: ['model.glass_transition_pressure'], unit: 'MPa', factor: 1e-6, min: 0.1, max: 1000, log: true },
    { id: 'min_separation_ratio', label: 'Lubrication floor S_min (nase: easo, washino)', keys: ['model.min_separation_ratio'], unit: '–', factor: 1, min: 1.001, max: 1.099, log: false },
  ];

  const PRESET_MODELS = ['easo', 'washino', 'davis-og', 'davis-pgt'];
  /// The composable model's slots, in the order of a composition's name (docs/models.md).
  const SLOTS = ['lubrication', 'rebound', 'bridge_volume', 'capillary', 'tangential'];
  const DEFAULT_PARTS = { lubrication: 'davis', rebound: 'glass-transition', bridge_volume: 'washino', capillary: 'rabinovich', tangential: 'none' };
  const DEFAULT_STOKES = { min: 0.2, max: 12, count: 40 };

  /// A number as TOML reads it back to the same double: JavaScript's shortest round-trip form,
  /// with ".0" where it would otherwise be an integer.
  function formatReal(x) {
    const s = String(x);
    return /[.eE]/.test(s) || !Number.isFinite(x) ? s : `${s}.0`;
  }

  /// Shown units → SI without the noise of the division (0.28 mm → 0.00028).
  function toSi(shown, factor) {
    return Number((shown / factor).toPrecision(15));
  }

  function fromSi(si, factor) {
    return Number((si * factor).toPrecision(15));
  }

  /// A slider's position (0..1000) ↔ the value it stands for, rounded to 3 significant digits
  /// so that links and files read cleanly.
  function sliderValue(control, position) {
    const f = position / 1000;
    const v = control.log && control.min > 0
      ? control.min * Math.pow(control.max / control.min, f)
      : control.min + (control.max - control.min) * f;
    return Number(v.toPrecision(3));
  }

  function sliderPosition(control, value) {
    const f = control.log && control.min > 0
      ? Math.log(value / control.min) / Math.log(control.max / control.min)
      : (value - control.min) / (control.max - control.min);
    return Math.round(1000 * Math.min(1, Math.max(0, f)));
  }

  /// The values of CASE_KEYS from a case's effective configuration (describeCase's "config").
  function valuesFromConfig(config) {
    const values = {};
    for (const [section, keys] of CASE_KEYS) {
      for (const key of keys) {
        const v = section ? config[section] && config[section][key] : config[key];
        if (v !== undefined && v !== null) values[section ? `${section}.${key}` : key] = v;
      }
    }
    return values;
  }

  function tomlValue(v) {
    return typeof v === 'number' ? formatReal(v) : typeof v === 'boolean' ? String(v) : JSON.stringify(String(v));
  }

  function stokesText(range) {
    return `${range.min}:${range.max}:${range.count}`;
  }

  function composition(parts) {
    return SLOTS.map((slot) => parts[slot]).join('+');
  }

  /// The models the view sweeps, in legend order: the chosen presets, then the composition.
  function sweptModels(view) {
    const models = PRESET_MODELS.filter((m) => view.models.includes(m));
    if (view.composed.on) models.push(composition(view.composed));
    return models;
  }

  /// The command that runs a view's sweep from its exported file.
  function commandLine(view, file) {
    return `pendular sweep ${file} --models ${sweptModels(view).join(',')} --stokes ${stokesText(view.stokes)}`;
  }

  /// The case as a TOML file that `pendular sweep` runs as the page does.
  function caseToml(view, file) {
    const lines = [
      `# Exported by the pendular explorer (from ${view.caseFile}).`,
      '# The curves of the page, computed by the program:',
      `#   ${commandLine(view, file || 'THIS_FILE.toml')}`,
    ];
    for (const [section, keys] of CASE_KEYS) {
      const present = keys.filter((k) => (section ? `${section}.${k}` : k) in view.values);
      if (!present.length) continue;
      if (section) lines.push('', `[${section}]`);
      for (const k of present) lines.push(`${k} = ${tomlValue(view.values[section ? `${section}.${k}` : k])}`);
    }
    return `${lines.join('\n')}\n`;
  }

  /// The view as a URL fragment: the case, the values that differ from it, the models and the
  /// Stokes axis. Read back by fromHash.
  function toHash(view, preset) {
    const p = new URLSearchParams();
    p.set('case', view.caseFile.replace(/^stokes-cradle-|\.toml$/g, ''));
    for (const [key, v] of Object.entries(view.values)) if (preset[key] !== v) p.set(key, typeof v === 'number' ? formatReal(v) : v);
    p.set('models', view.models.join(','));
    if (view.composed.on) p.set('parts', composition(view.composed));
    p.set('st', stokesText(view.stokes));
    return `#${p.toString()}`;
  }

  /// What a fragment asks for (the caller checks the values through the engine): {caseId,
  /// values, models, parts, stokes}, with nulls for what it leaves out.
  function fromHash(hash) {
    const p = new URLSearchParams(hash.replace(/^#/, ''));
    const out = { caseId: p.get('case'), values: {}, models: null, parts: null, stokes: null };
    for (const [key, v] of p.entries()) {
      if (['case', 'models', 'parts', 'st'].includes(key)) continue;
      const n = Number(v);
      out.values[key] = v.trim() !== '' && Number.isFinite(n) ? n : v;
    }
    if (p.has('models')) out.models = p.get('models').split(',').filter((m) => PRESET_MODELS.includes(m));
    if (p.has('parts')) {
      const parts = p.get('parts').split('+');
      if (parts.length === SLOTS.length) out.parts = Object.fromEntries(SLOTS.map((s, k) => [s, parts[k]]));
    }
    if (p.has('st')) {
      const [min, max, count] = p.get('st').split(':').map(Number);
      if ([min, max, count].every(Number.isFinite)) out.stokes = { min, max, count };
    }
    return out;
  }

  /// Measured points from `pendular analyze`'s measurements.csv (or any CSV with `stokes` and
  /// `restitution`, optional `*_error` columns; `#` lines are comments). Throws an Error naming
  /// the file, row and column of what it cannot read.
  function parseMeasurements(text, fileName) {
    const rows = text.split(/\r?\n/).map((line, k) => [line, k + 1]).filter(([line]) => line.trim() && !line.startsWith('#'));
    if (!rows.length) throw new Error(`${fileName}: no rows`);
    const split = (line) => line.split(',').map((f) => f.trim().replace(/^"(.*)"$/, '$1'));
    const header = split(rows[0][0]);
    const column = (...names) => names.map((n) => header.indexOf(n)).find((i) => i >= 0);
    const st = column('stokes', 'St');
    const e = column('restitution', 'e');
    if (st === undefined || e === undefined)
      throw new Error(`${fileName}:${rows[0][1]}: the header needs columns 'stokes' and 'restitution' (it has ${header.join(', ')})`);
    const stErr = column('stokes_error');
    const eErr = column('restitution_error', 'sigma_e');
    const points = [];
    for (const [line, row] of rows.slice(1)) {
      const f = split(line);
      const read = (i, what) => {
        if (i === undefined) return 0;
        const v = Number(f[i]);
        if (f[i] === undefined || f[i] === '' || !Number.isFinite(v)) throw new Error(`${fileName}:${row}:${i + 1}: ${what} '${f[i] ?? ''}' is not a number`);
        return v;
      };
      points.push({ stokes: read(st, 'stokes'), restitution: read(e, 'restitution'), stokesError: read(stErr, 'stokes_error'), restitutionError: read(eErr, 'restitution_error') });
    }
    return points;
  }

  return {
    CASE_KEYS, CONTROLS, PRESET_MODELS, SLOTS, DEFAULT_PARTS, DEFAULT_STOKES,
    formatReal, toSi, fromSi, sliderValue, sliderPosition, valuesFromConfig, caseToml, commandLine,
    composition, sweptModels, stokesText, toHash, fromHash, parseMeasurements,
  };
})();
