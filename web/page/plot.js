// The explorer's two figures, drawn with uPlot (npm `uplot`, bundled into the site's vendor/):
// e against St for the chosen models with measured points over them, and the displacements of
// one collision (the paper's Fig. 3). Classic script: `Pendular.plot`.
'use strict';
var Pendular = globalThis.Pendular || (globalThis.Pendular = {});

Pendular.plot = (function () {
  /// Okabe–Ito colours: distinct for the common colour-vision deficiencies.
  const MODEL_COLOURS = { easo: '#E69F00', washino: '#0072B2', 'davis-og': '#009E73', 'davis-pgt': '#D55E00' };
  const COMPOSED_COLOUR = '#CC79A7';
  const AXIS_FONT = '13px system-ui, sans-serif';

  /// A log axis labelled at 1, 2 and 5 of each decade only (uPlot also ticks the range's ends).
  function logTickLabel(v) {
    const decade = Math.pow(10, Math.floor(Math.log10(v) + 1e-9));
    const digit = Math.round(v / decade);
    return Math.abs(v / decade - digit) < 1e-6 && [1, 2, 5].includes(digit) ? String(Number(v.toPrecision(1))) : '';
  }

  function colourOf(model) {
    return MODEL_COLOURS[model] || COMPOSED_COLOUR;
  }

  function sizeOf(container, aspect) {
    const width = Math.max(280, Math.floor(container.clientWidth));
    return { width, height: Math.max(220, Math.min(520, Math.round(width * aspect))) };
  }

  /// Keeps a chart as wide as its container.
  function followWidth(chart, container, aspect) {
    new ResizeObserver(() => {
      const size = sizeOf(container, aspect);
      if (size.width !== chart.width || size.height !== chart.height) chart.setSize(size);
    }).observe(container);
  }

  /// Measured points' error bars (σ in e and in St), drawn over the series.
  function errorBars(measured) {
    return (u) => {
      if (!measured.length) return;
      const ctx = u.ctx;
      ctx.save();
      ctx.strokeStyle = '#222';
      ctx.lineWidth = Math.max(1, devicePixelRatio);
      for (const p of measured) {
        const x = u.valToPos(p.stokes, 'x', true);
        const y = u.valToPos(p.restitution, 'y', true);
        ctx.beginPath();
        if (p.restitutionError > 0) {
          ctx.moveTo(x, u.valToPos(p.restitution - p.restitutionError, 'y', true));
          ctx.lineTo(x, u.valToPos(p.restitution + p.restitutionError, 'y', true));
        }
        if (p.stokesError > 0 && p.stokes - p.stokesError > 0) {
          ctx.moveTo(u.valToPos(p.stokes - p.stokesError, 'x', true), y);
          ctx.lineTo(u.valToPos(p.stokes + p.stokesError, 'x', true), y);
        }
        ctx.stroke();
      }
      ctx.restore();
    };
  }

  /// The e–St figure in `container`. onPick(model, stokes) is called when a point is clicked.
  function createCurves(container, onPick) {
    let measured = [];
    let models = [];
    let chart = null;

    function build(data, curves) {
      if (chart) chart.destroy();
      const series = [{ label: 'St' }];
      for (const c of curves) {
        series.push({ label: c.legend || c.label, stroke: colourOf(c.model), width: 2, spanGaps: false, points: { show: true, size: 5, fill: colourOf(c.model) } });
      }
      if (measured.length) {
        series.push({ label: 'measured', stroke: '#222', width: 0, paths: () => null, points: { show: true, size: 8, fill: '#222', stroke: '#222' } });
      }
      const options = {
        ...sizeOf(container, 0.62),
        title: '',
        scales: { x: { time: false, distr: 3, range: (u, min, max) => [min / 1.12, max * 1.12] }, y: { range: [0, 1] } },
        axes: [
          { label: 'Stokes number St = m_eff u₀ / (6π μ r_eff²)', font: AXIS_FONT, labelFont: AXIS_FONT, grid: { stroke: '#e4e4e4' }, values: (u, splits) => splits.map(logTickLabel), filter: (u, splits) => splits },
          { label: 'restitution e (–)', font: AXIS_FONT, labelFont: AXIS_FONT, grid: { stroke: '#e4e4e4' }, values: (u, splits) => splits.map((v) => String(Number(v.toFixed(2)))) },
        ],
        series,
        cursor: { points: { size: 9 }, drag: { x: false, y: false } },
        legend: { live: true },
        hooks: { draw: [errorBars(measured)] },
      };
      chart = new uPlot(options, data, container);
      followWidth(chart, container, 0.62);
      chart.over.addEventListener('click', () => {
        const idx = chart.cursor.idx;
        if (idx === null || idx === undefined) return;
        let best = null;
        for (let s = 1; s <= models.length; ++s) {
          const v = chart.data[s][idx];
          if (v === null || v === undefined || !chart.series[s].show) continue;
          const d = Math.abs(chart.valToPos(v, 'y') - chart.cursor.top);
          if (best === null || d < best.d) best = { d, s };
        }
        if (best) onPick(models[best.s - 1], chart.data[0][idx]);
      });
    }

    return {
      /// stokes: the sweep's St values; curves: [{model, label, e: [...]}] (null where undecided).
      update(stokes, curves) {
        models = curves.map((c) => c.model);
        const tables = [[stokes, ...curves.map((c) => c.e)]];
        if (measured.length) {
          const sorted = [...measured].sort((a, b) => a.stokes - b.stokes);
          tables.push([sorted.map((p) => p.stokes), sorted.map((p) => p.restitution)]);
        }
        build(tables.length > 1 ? uPlot.join(tables) : tables[0], curves);
      },
      setMeasured(points) {
        measured = points;
      },
      seriesCount() {
        return chart ? chart.series.length - 1 : 0;
      },
      /// Where (page pixels) the k-th point of the m-th curve is drawn; null where it is not.
      pointPosition(m, k) {
        const v = chart && chart.data[m + 1] ? chart.data[m + 1][k] : null;
        if (v === null || v === undefined) return null;
        const box = chart.over.getBoundingClientRect();
        return { x: box.left + chart.valToPos(chart.data[0][k], 'x'), y: box.top + chart.valToPos(v, 'y') };
      },
    };
  }

  /// The displacements of both spheres through one collision, from where they were when the
  /// films touched (the paper's Fig. 3), and the gap.
  function createTrajectory(container) {
    let chart = null;
    return {
      show(trajectory, model) {
        if (chart) chart.destroy();
        const t = trajectory.t.map((v) => v * 1e3);
        const x1 = trajectory.x1.map((v) => (v - trajectory.x1[0]) * 1e3);
        const x2 = trajectory.x2.map((v) => (v - trajectory.x2[0]) * 1e3);
        const gap = trajectory.gap.map((v) => v * 1e3);
        chart = new uPlot({
          ...sizeOf(container, 0.5),
          scales: { x: { time: false } },
          axes: [
            { label: 'time since the films touched (ms)', font: AXIS_FONT, labelFont: AXIS_FONT, grid: { stroke: '#e4e4e4' } },
            { label: 'displacement, gap (mm)', font: AXIS_FONT, labelFont: AXIS_FONT, grid: { stroke: '#e4e4e4' } },
          ],
          series: [
            { label: 't (ms)' },
            { label: 'sphere 1 (striker)', stroke: colourOf(model), width: 2 },
            { label: 'sphere 2 (target)', stroke: '#555', width: 2 },
            { label: 'gap', stroke: '#999', width: 1.5, dash: [6, 4] },
          ],
          cursor: { drag: { x: true, y: false } },
        }, [t, x1, x2, gap], container);
        followWidth(chart, container, 0.5);
      },
    };
  }

  return { colourOf, createCurves, createTrajectory };
})();
