// The study viewer's script (reports/viewer/viewer.html; docs/report.md, "The viewer").
// Plain JavaScript and SVG, no network: the data is the JSON element #viewer-data.
//
// URL hash options (also used by the browser test, tests/viewer):
//   #cond=NAME&run=K   select a condition and run (default: the first condition, its best run)
//   #step=N|end        start at step N or at the last step
//   #autoplay          play at once; speed=N (steps per frame) or speed=max (about 20 frames)
//   #hover=G           show Figure 8's read-out at generation G
//   #sweep             replay every embedded run to its end and list the final states in #sweep
(function () {
  'use strict';

  var SVG_NS = 'http://www.w3.org/2000/svg';
  var FRAME_MS = 30;
  var WORLD_PX = 480;  // the world's longer side, in CSS pixels
  var WORLD_MARGIN = 30;

  // Figure 7's colours; the browser test reads them from #viewer-state.
  var PALETTE = {
    background: '#ffffff',
    charger: '#ffd94a',
    chargerStroke: '#8a6d00',
    obstacle: '#6e6e6e',
    covered: '#0072b2',
    coveredOpacity: 0.3,
    grid: '#c8c8c8',
    coverage: '#0072b2',
    charge: '#d55e00',
    ahead: '#b8b8b8',
    robot: '#000000'
  };
  // Figure 8's series colours and dashes (reports/src/plot.cpp, series_style).
  var SERIES = [
    ['#0072B2', ''], ['#E69F00', '9 4'], ['#000000', '2 3'], ['#CC79A7', '12 3 3 3'],
    ['#009E73', '6 2 2 2 2 2'], ['#D55E00', '4 4'], ['#56B4E9', '14 4'], ['#666666', '1 2']
  ];
  // Series i's [colour, dash], as series_style: beyond the 8, the colour cycles and the dash
  // shifts by the cycle.
  function seriesStyle(i) {
    var n = SERIES.length, cycle = Math.floor(i / n);
    return [SERIES[i % n][0], SERIES[(i + cycle) % n][1]];
  }

  var data = JSON.parse(document.getElementById('viewer-data').textContent);
  var options = parseHash(window.location.hash);
  var stateElement = document.getElementById('viewer-state');

  var view = {
    condition: null,  // index into data.conditions
    run: null,        // index into that condition's runs
    replay: null,     // replay() of the selected run
    step: 0,
    playing: false,
    finished: false,
    timer: null,
    speed: 5
  };
  var world = {};  // the world figure's elements for the selected condition
  var pointAtGeneration = null;  // Figure 8's pointer, set by buildCurves

  // ---- small helpers ------------------------------------------------------------------------

  function parseHash(hash) {
    var out = {};
    hash.replace(/^#/, '').split('&').forEach(function (part) {
      if (!part) return;
      var eq = part.indexOf('=');
      var key = decodeURIComponent(eq < 0 ? part : part.slice(0, eq));
      out[key] = eq < 0 ? true : decodeURIComponent(part.slice(eq + 1));
    });
    return out;
  }

  function svg(name, attributes, parent) {
    var element = document.createElementNS(SVG_NS, name);
    Object.keys(attributes || {}).forEach(function (key) {
      element.setAttribute(key, String(attributes[key]));
    });
    if (parent) parent.appendChild(element);
    return element;
  }

  function clear(element) {
    while (element.firstChild) element.removeChild(element.firstChild);
  }

  function fix3(v) {
    var s = v.toFixed(3);
    return s === '-0.000' ? '0.000' : s;
  }

  // Integral values as integers (as report.md prints fitness), others with 3 decimals.
  function fitnessText(v) {
    return Number.isInteger(v) ? String(v) : fix3(v);
  }

  function configValue(condition, key, fallback) {
    var v = condition.config[key];
    return v === undefined ? fallback : v;
  }

  function configNumber(condition, key, fallback) {
    return Number(configValue(condition, key, String(fallback)));
  }

  // ---- the cell rule ------------------------------------------------------------------------

  function gridOf(w) {
    return { columns: Math.ceil(w.width / w.cell), rows: Math.ceil(w.height / w.cell) };
  }

  // The cells (row * columns + column) each move marked, from best_cells.tsv (run.marks: step,
  // column, row per cell, in the order the simulator marked them): the page never derives cells
  // from the path. A results folder of format 1 records none.
  function marksByStep(condition, run) {
    var grid = gridOf(condition.world), out = new Array(run.x.length);
    var marks = run.marks || [];
    for (var k = 0; k + 2 < marks.length; k += 3) {
      var step = marks[k];
      (out[step] = out[step] || []).push(marks[k + 2] * grid.columns + marks[k + 1]);
    }
    return out;
  }

  // The clean replay's result (summary.json's replayed), which the path and the cells are of;
  // a format 1 folder has only the recorded one.
  function replayedFitness(run) {
    return run.replayed_fitness !== undefined ? run.replayed_fitness : run.fitness;
  }
  function replayedCells(run) {
    return run.replayed_cells !== undefined ? run.replayed_cells : run.cells;
  }

  function inRect(rect, x, y) {
    return x >= rect[0] && x <= rect[2] && y >= rect[1] && y <= rect[3];
  }

  // Why the fitness after each step cannot be derived from the path alone ('' when it can).
  function notDerivable(condition, run) {
    if (!run.marks)
      return 'this results folder (format 1) does not record the cells the simulator marked';
    var fn = configValue(condition, 'fitness.function', 'two_phase');
    var families = ['two_phase', 'coverage_only', 'charge_only', 'weighted', 'battery'];
    if (families.indexOf(fn) < 0)
      return 'fitness.function = ' + fn + ' is not replayed by the viewer';
    if (fn !== 'battery' && configValue(condition, 'world.charger_test', 'centre') !== 'centre')
      return 'world.charger_test = ' + configValue(condition, 'world.charger_test', '') +
             ' tests a point the path file does not hold';
    if (fn === 'battery' && configValue(condition, 'fitness.recover_cells', 'false') !== 'false')
      return 'fitness.recover_cells = true counts cells afresh after recharges';
    return '';
  }

  // The run replayed move by move: for each step s = 0..n the covered-cell count and the
  // fitness so far (the fitness function's rule, docs/fitness.md), and the step at which each
  // cell is first marked.
  function replay(condition, run) {
    var w = condition.world, grid = gridOf(w), n = run.x.length;
    var fn = configValue(condition, 'fitness.function', 'two_phase');
    var firstStep = new Int32Array(grid.columns * grid.rows);  // 0 = never marked
    var cells = new Int32Array(n + 1), fitness = new Float64Array(n + 1);
    var coverageSteps = configNumber(condition, 'fitness.coverage_steps', 5000);
    var chargeSteps = configNumber(condition, 'fitness.charge_steps', 5000);
    var target = configNumber(condition, 'fitness.coverage_target', 0) || grid.columns * grid.rows;
    var exactly = configValue(condition, 'fitness.coverage_test', 'at_least') === 'exactly';
    var alpha = fn === 'weighted' ? configNumber(condition, 'fitness.alpha', 1) : 1;
    var beta = fn === 'weighted' ? configNumber(condition, 'fitness.beta', 1) : 1;
    var survival = configNumber(condition, 'fitness.survival_weight', 0.05);
    var count = 0, coverageBonus = 0, chargeBonus = 0, jCoverage = 0, jCharge = 0;
    var byStep = marksByStep(condition, run);
    for (var i = 0; i < n; ++i) {
      var marked = byStep[i] || [];
      for (var k = 0; k < marked.length; ++k)
        if (!firstStep[marked[k]]) {
          firstStep[marked[k]] = i + 1;
          ++count;
        }
      if (fn === 'battery') {
        fitness[i + 1] = count + survival * (i + 1);
      } else {
        if (run.phase.charAt(i) === 'c') {
          var j = jCoverage++;
          if (exactly ? count === target : count >= target) coverageBonus = coverageSteps - j;
        } else {
          var jc = jCharge++;
          if (inRect(w.charger, run.x[i], run.y[i])) chargeBonus = chargeSteps - jc;
        }
        fitness[i + 1] = alpha * (count + coverageBonus) + beta * chargeBonus;
      }
      cells[i + 1] = count;
    }
    var reason = notDerivable(condition, run);
    if (!reason && fitness[n] !== replayedFitness(run))
      reason = 'the replayed final fitness ' + fitnessText(fitness[n]) +
               ' differs from summary.json\'s ' + fitnessText(replayedFitness(run));
    if (!reason && cells[n] !== replayedCells(run))
      reason = 'the replayed cell count ' + cells[n] + ' differs from summary.json\'s ' +
               replayedCells(run);
    return { n: n, cells: cells, fitness: fitness, firstStep: firstStep, grid: grid,
             exact: !reason, reason: reason };
  }

  // ---- the world figure ---------------------------------------------------------------------

  function buildWorld(condition) {
    var w = condition.world, element = document.getElementById('world');
    var scale = WORLD_PX / Math.max(w.width, w.height);
    var width = w.width * scale + 2 * WORLD_MARGIN, height = w.height * scale + 2 * WORLD_MARGIN;
    clear(element);
    element.setAttribute('width', width);
    element.setAttribute('height', height);
    element.setAttribute('viewBox', '0 0 ' + width + ' ' + height);
    var X = function (x) { return WORLD_MARGIN + x * scale; };
    var Y = function (y) { return WORLD_MARGIN + (w.height - y) * scale; };
    var rectOf = function (r, attributes, parent) {
      // Clipped to the world: obstacles may reach past the border.
      var x0 = Math.max(0, r[0]), y0 = Math.max(0, r[1]);
      var x1 = Math.min(w.width, r[2]), y1 = Math.min(w.height, r[3]);
      if (!(x1 > x0 && y1 > y0)) return null;
      attributes.x = X(x0);
      attributes.y = Y(y1);
      attributes.width = (x1 - x0) * scale;
      attributes.height = (y1 - y0) * scale;
      return svg('rect', attributes, parent);
    };
    svg('rect', { x: X(0), y: Y(w.height), width: w.width * scale, height: w.height * scale,
                  fill: PALETTE.background, stroke: '#000000' }, element);
    rectOf(w.charger, { 'class': 'charger', fill: PALETTE.charger, stroke: PALETTE.chargerStroke },
           element);
    w.obstacles.forEach(function (o) {
      rectOf(o, { 'class': 'obstacle', fill: PALETTE.obstacle, stroke: '#000000' }, element);
    });
    // One rectangle per cell, shown once the robot has marked it.
    var grid = gridOf(w), cellGroup = svg('g', { 'class': 'cells' }, element), cellRects = [];
    for (var r = 0; r < grid.rows; ++r)
      for (var c = 0; c < grid.columns; ++c)
        cellRects.push(rectOf([c * w.cell, r * w.cell, (c + 1) * w.cell, (r + 1) * w.cell],
                              { fill: PALETTE.covered, 'fill-opacity': PALETTE.coveredOpacity,
                                visibility: 'hidden' }, cellGroup));
    if (w.cell * scale >= 3) {
      var d = '';
      for (var gc = 1; gc < grid.columns; ++gc)
        d += 'M' + X(gc * w.cell) + ' ' + Y(0) + 'V' + Y(w.height);
      for (var gr = 1; gr < grid.rows; ++gr)
        d += 'M' + X(0) + ' ' + Y(gr * w.cell) + 'H' + X(w.width);
      svg('path', { 'class': 'grid', d: d, stroke: PALETTE.grid, 'stroke-width': 0.6,
                    fill: 'none' }, element);
    }
    // Axis ticks every 20% of the longer side, at round values.
    var tickStep = niceStep(Math.max(w.width, w.height) / 5);
    var axes = svg('g', { 'font-size': 11, fill: '#000000' }, element);
    for (var tx = 0; tx <= w.width + 1e-9; tx += tickStep)
      svg('text', { x: X(tx), y: Y(0) + 15, 'text-anchor': 'middle' }, axes).textContent =
          String(+tx.toFixed(6));
    for (var ty = 0; ty <= w.height + 1e-9; ty += tickStep)
      svg('text', { x: X(0) - 5, y: Y(ty) + 4, 'text-anchor': 'end' }, axes).textContent =
          String(+ty.toFixed(6));
    var ahead = svg('polyline', { 'class': 'path-ahead', fill: 'none', stroke: PALETTE.ahead,
                                  'stroke-width': 1 }, element);
    var travelled = svg('g', { 'class': 'path-travelled', fill: 'none', 'stroke-width': 1.6 },
                        element);
    var start = svg('g', { 'class': 'start' }, element);
    svg('circle', { cx: X(w.start[0]), cy: Y(w.start[1]), r: 4, fill: '#ffffff',
                    stroke: '#000000', 'stroke-width': 1.2 }, start);
    svg('line', { x1: X(w.start[0]), y1: Y(w.start[1]),
                  x2: X(w.start[0]) + 9 * Math.cos(w.start[2]),
                  y2: Y(w.start[1]) - 9 * Math.sin(w.start[2]), stroke: '#000000',
                  'stroke-width': 1.2 }, start);
    var robot = svg('circle', { 'class': 'robot', r: 5, fill: PALETTE.robot, stroke: '#ffffff',
                                'stroke-width': 1.5 }, element);
    world = { condition: condition, element: element, X: X, Y: Y, scale: scale,
              cellRects: cellRects, ahead: ahead, travelled: travelled, robot: robot };
    drawLegend();
  }

  function niceStep(raw) {
    var p = Math.pow(10, Math.floor(Math.log10(raw)));
    var m = raw / p;
    return (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10) * p;
  }

  function drawLegend() {
    var legend = document.getElementById('legend');
    clear(legend);
    var entries = [
      ['charger', PALETTE.charger, 1], ['obstacle', PALETTE.obstacle, 1],
      ['cell covered so far', PALETTE.covered, PALETTE.coveredOpacity],
      ['path, coverage phase', PALETTE.coverage, 1], ['path, return to the charger', PALETTE.charge, 1],
      ['path still ahead', PALETTE.ahead, 1], ['robot (black dot); start pose (circle)', PALETTE.robot, 1]
    ];
    entries.forEach(function (e) {
      var item = document.createElement('li');
      var swatch = document.createElement('span');
      swatch.className = 'swatch';
      swatch.style.background = e[1];
      swatch.style.opacity = e[2];
      item.appendChild(swatch);
      item.appendChild(document.createTextNode(e[0]));
      legend.appendChild(item);
    });
  }

  function pointsText(run, from, to, withStart) {
    var parts = [];
    var w = world.condition.world;
    if (withStart) parts.push(world.X(w.start[0]) + ',' + world.Y(w.start[1]));
    for (var i = from; i < to; ++i) parts.push(world.X(run.x[i]) + ',' + world.Y(run.y[i]));
    return parts.join(' ');
  }

  // The travelled part of the path, one polyline per stretch of one phase.
  function drawTravelled(run, step) {
    clear(world.travelled);
    var i = 0;
    while (i < step) {
      var phase = run.phase.charAt(i), end = i;
      while (end < step && run.phase.charAt(end) === phase) ++end;
      // Each stretch starts where the previous one ended (the first at the start pose).
      var from = i === 0 ? 0 : i - 1;
      var attributes = { points: pointsText(run, from, end, i === 0),
                         stroke: phase === 'c' ? PALETTE.coverage : PALETTE.charge,
                         'class': phase === 'c' ? 'path-coverage' : 'path-charge' };
      if (phase !== 'c') attributes['stroke-dasharray'] = '5 3';
      svg('polyline', attributes, world.travelled);
      i = end;
    }
  }

  // ---- selection and playback ---------------------------------------------------------------

  function selectedCondition() {
    return data.conditions[view.condition];
  }

  function selectedRun() {
    return selectedCondition().runs[view.run];
  }

  function selectCondition(index, runNumber) {
    pause();
    view.condition = index;
    var condition = selectedCondition();
    var select = document.getElementById('run');
    clear(select);
    condition.runs.forEach(function (run, i) {
      var option = document.createElement('option');
      option.value = String(i);
      option.textContent = 'run ' + run.run + (run.run === condition.best_run ? ' (best)' : '') +
                           ': fitness ' + fitnessText(run.fitness);
      select.appendChild(option);
    });
    document.getElementById('condition').value = String(index);
    buildWorld(condition);
    if (condition.runs.length === 0) {
      view.run = null;
      view.replay = null;
      setStep(0);
      return;
    }
    var wanted = runNumber === undefined ? condition.best_run : runNumber;
    var at = 0;
    condition.runs.forEach(function (run, i) {
      if (run.run === wanted) at = i;
    });
    selectRun(at);
  }

  function selectRun(index) {
    pause();
    view.run = index;
    document.getElementById('run').value = String(index);
    var run = selectedRun();
    view.replay = replay(selectedCondition(), run);
    world.ahead.setAttribute('points', pointsText(run, 0, run.x.length, true));
    var slider = document.getElementById('step');
    slider.max = String(run.x.length);
    setStep(0);
  }

  function setStep(step) {
    var condition = selectedCondition();
    var run = view.run === null ? null : selectedRun();
    var n = run ? run.x.length : 0;
    view.step = Math.max(0, Math.min(n, Math.floor(step)));
    view.finished = n > 0 && view.step === n;
    document.getElementById('step').value = String(view.step);
    var w = condition.world;
    var x = w.start[0], y = w.start[1], phase = '';
    if (run && view.step > 0) {
      x = run.x[view.step - 1];
      y = run.y[view.step - 1];
      phase = run.phase.charAt(view.step - 1) === 'c' ? 'coverage' : 'return to the charger';
    } else if (run) {
      phase = run.phase.charAt(0) === 'c' ? 'coverage' : 'return to the charger';
    }
    world.robot.setAttribute('cx', world.X(x));
    world.robot.setAttribute('cy', world.Y(y));
    var cells = 0, fitness = null;
    if (run) {
      var rp = view.replay;
      for (var c = 0; c < world.cellRects.length; ++c) {
        var first = rp.firstStep[c];
        if (world.cellRects[c])
          world.cellRects[c].setAttribute('visibility',
                                          first > 0 && first <= view.step ? 'visible' : 'hidden');
      }
      cells = rp.cells[view.step];
      fitness = rp.fitness[view.step];
      drawTravelled(run, view.step);
    } else {
      clear(world.travelled);
    }
    document.getElementById('step-text').textContent = view.step + ' / ' + n;
    document.getElementById('readout-step').textContent = view.step + ' of ' + n;
    document.getElementById('readout-phase').textContent = run ? phase : 'no complete trial';
    document.getElementById('readout-position').textContent =
        '(' + fix3(x) + ', ' + fix3(y) + ')';
    var grid = gridOf(w), total = grid.columns * grid.rows;
    document.getElementById('readout-cells').textContent =
        cells + ' of ' + total + (run ? ' (summary.json: ' + replayedCells(run) + ' at the end)' : '');
    var label = document.getElementById('readout-fitness-label');
    var value = document.getElementById('readout-fitness');
    var note = document.getElementById('fitness-note');
    if (run && view.replay.exact) {
      label.textContent = 'Fitness so far';
      value.textContent = fitnessText(fitness);
      note.textContent = 'The fitness so far is replayed from the path and the cells the ' +
                         'simulator marked (best_cells.tsv; cells + the bonuses of ' +
                         'docs/fitness.md); at the last step it equals summary.json\'s final ' +
                         'fitness of the clean replay, ' + fitnessText(replayedFitness(run)) + '.';
    } else {
      label.textContent = 'Final fitness';
      value.textContent = run ? fitnessText(replayedFitness(run)) + ' (summary.json, clean replay)' : '—';
      note.textContent = run ? 'The fitness so far is not shown: ' + view.replay.reason +
                               '. Shown instead: the covered-cell count so far and the trial\'s ' +
                               'final fitness from summary.json.' : '';
    }
    publishState({ x: x, y: y, phase: phase, cells: cells,
                   fitness: run && view.replay.exact ? fitness : null });
  }

  function play() {
    if (view.run === null) return;
    if (view.step >= selectedRun().x.length) setStep(0);
    view.playing = true;
    publishState();
    tick();
  }

  function tick() {
    if (!view.playing) return;
    var n = selectedRun().x.length;
    setStep(view.step + view.speed);
    if (view.step >= n) {
      pause();
      return;
    }
    view.timer = window.setTimeout(tick, FRAME_MS);
  }

  function pause() {
    view.playing = false;
    if (view.timer !== null) window.clearTimeout(view.timer);
    view.timer = null;
    publishState();
  }

  // ---- state for readers and tests ----------------------------------------------------------

  var lastState = {};
  function publishState(now) {
    if (now) lastState = now;
    var condition = view.condition === null ? null : selectedCondition();
    var run = view.run === null || !condition ? null : selectedRun();
    var s = {
      ready: 'true',
      condition: condition ? condition.name : '',
      run: run ? run.run : '',
      step: view.step,
      steps: run ? run.x.length : 0,
      x: lastState.x,
      y: lastState.y,
      phase: lastState.phase,
      cells: lastState.cells,
      fitness: lastState.fitness === null || lastState.fitness === undefined ? '' : lastState.fitness,
      fitnessExact: run ? String(view.replay.exact) : 'false',
      playing: String(view.playing),
      finished: String(view.finished)
    };
    window.viewerState = s;
    Object.keys(s).forEach(function (key) {
      stateElement.setAttribute('data-' + key.replace(/[A-Z]/g, function (ch) {
        return '-' + ch.toLowerCase();
      }), String(s[key]));
    });
  }

  // Where the world's origin (0, 0) lies on the page, in CSS pixels, and the palette: for the
  // browser test's screenshot check.
  function publishLayout() {
    var box = world.element.getBoundingClientRect();
    var h = world.condition.world.height;
    stateElement.setAttribute('data-origin-left', String(box.left + window.scrollX + world.X(0)));
    stateElement.setAttribute('data-origin-top', String(box.top + window.scrollY + world.Y(0)));
    stateElement.setAttribute('data-px-per-unit', String(world.scale));
    stateElement.setAttribute('data-world-height', String(h));
    Object.keys(PALETTE).forEach(function (key) {
      stateElement.setAttribute('data-palette-' + key.replace(/[A-Z]/g, function (ch) {
        return '-' + ch.toLowerCase();
      }), String(PALETTE[key]));
    });
  }

  // ---- Figure 8 -----------------------------------------------------------------------------

  function buildCurves() {
    var element = document.getElementById('curves');
    var series = data.conditions.filter(function (c) { return c.curve.length > 0; });
    // The legend (20 px an entry, about 7 px a character) sets the right margin and, with many
    // conditions, the height.
    var longest = 0;
    series.forEach(function (c) { longest = Math.max(longest, c.name.length + 10); });
    var left = 70, top = 14, bottom = 46, right = Math.max(190, 60 + 7 * longest);
    var width = Math.max(860, left + right + 430);
    var height = Math.max(380, top + 12 + 20 * series.length + bottom);
    element.setAttribute('width', width);
    element.setAttribute('height', height);
    element.setAttribute('viewBox', '0 0 ' + width + ' ' + height);
    if (series.length === 0) {
      svg('text', { x: 20, y: 30 }, element).textContent = 'No complete trial: no curves.';
      return;
    }
    var gMax = 0, lo = Infinity, hi = -Infinity;
    series.forEach(function (c) {
      gMax = Math.max(gMax, c.curve.length - 1);
      c.curve.forEach(function (v) {
        lo = Math.min(lo, v);
        hi = Math.max(hi, v);
      });
    });
    if (hi === lo) {
      hi += 1;
      lo -= 1;
    }
    var yStep = niceStep((hi - lo) / 5);
    lo = Math.floor(lo / yStep) * yStep;
    hi = Math.ceil(hi / yStep) * yStep;
    var pw = width - left - right, ph = height - top - bottom;
    var X = function (g) { return left + (gMax > 0 ? g / gMax : 0) * pw; };
    var Y = function (v) { return top + (hi - v) / (hi - lo) * ph; };
    svg('rect', { x: left, y: top, width: pw, height: ph, fill: '#ffffff', stroke: '#000000' },
        element);
    var axes = svg('g', { 'font-size': 12, fill: '#000000' }, element);
    var decimals = Math.max(0, -Math.floor(Math.log10(yStep) + 1e-9));
    for (var v = lo; v <= hi + yStep * 1e-6; v += yStep) {
      svg('line', { x1: left, x2: left + pw, y1: Y(v), y2: Y(v), stroke: '#e4e4e4' }, axes);
      svg('text', { x: left - 6, y: Y(v) + 4, 'text-anchor': 'end' }, axes).textContent =
          v.toFixed(decimals);
    }
    var xStep = gMax > 0 ? Math.max(1, niceStep(gMax / 8)) : 1;
    for (var g = 0; g <= gMax; g += xStep)
      svg('text', { x: X(g), y: top + ph + 16, 'text-anchor': 'middle' }, axes).textContent =
          String(g);
    svg('text', { x: left + pw / 2, y: height - 8, 'text-anchor': 'middle' }, axes).textContent =
        'Generation';
    svg('text', { x: 16, y: top + ph / 2, 'text-anchor': 'middle',
                  transform: 'rotate(-90 16 ' + (top + ph / 2) + ')' }, axes).textContent =
        'Mean gbest fitness across runs';
    var legend = svg('g', { 'font-size': 12 }, element);
    series.forEach(function (c, i) {
      var style = seriesStyle(i);
      var points = c.curve.map(function (value, gen) { return X(gen) + ',' + Y(value); });
      var attributes = { 'class': 'series', 'data-label': c.name, points: points.join(' '),
                         fill: 'none', stroke: style[0], 'stroke-width': 2 };
      if (style[1]) attributes['stroke-dasharray'] = style[1];
      svg('polyline', attributes, element);
      var ly = top + 12 + i * 20;
      var la = { x1: left + pw + 14, x2: left + pw + 44, y1: ly, y2: ly, stroke: style[0],
                 'stroke-width': 2 };
      if (style[1]) la['stroke-dasharray'] = style[1];
      svg('line', la, legend);
      svg('text', { x: left + pw + 50, y: ly + 4 }, legend).textContent =
          c.name + ' (n = ' + c.runs_complete + ')';
    });
    var cursor = svg('line', { y1: top, y2: top + ph, stroke: '#000000', 'stroke-width': 0.8,
                               visibility: 'hidden' }, element);
    var dots = series.map(function (c, i) {
      return svg('circle', { r: 3.5, fill: seriesStyle(i)[0], visibility: 'hidden' },
                 element);
    });
    var readout = document.getElementById('curve-readout');
    var show = function (gen) {
      gen = Math.max(0, Math.min(gMax, Math.round(gen)));
      cursor.setAttribute('x1', X(gen));
      cursor.setAttribute('x2', X(gen));
      cursor.setAttribute('visibility', 'visible');
      var parts = [];
      series.forEach(function (c, i) {
        if (gen >= c.curve.length) return;
        dots[i].setAttribute('cx', X(gen));
        dots[i].setAttribute('cy', Y(c.curve[gen]));
        dots[i].setAttribute('visibility', 'visible');
        parts.push(c.name + ' ' + fix3(c.curve[gen]));
      });
      readout.textContent = 'Generation ' + gen + ': mean gbest fitness ' + parts.join(', ');
      readout.setAttribute('data-generation', String(gen));
    };
    // The hit area: the plot rectangle, in the SVG's own pixels.
    var hit = svg('rect', { x: left, y: top, width: pw, height: ph, fill: '#ffffff',
                            'fill-opacity': 0 }, element);
    hit.addEventListener('mousemove', function (event) {
      var box = element.getBoundingClientRect();
      var px = (event.clientX - box.left) * width / box.width;
      show(gMax > 0 ? (px - left) / pw * gMax : 0);
    });
    // #hover=G: a real mousemove over generation G, through the handler above.
    pointAtGeneration = function (gen) {
      var box = element.getBoundingClientRect();
      hit.dispatchEvent(new MouseEvent('mousemove', {
        clientX: box.left + X(gen) * box.width / width,
        clientY: box.top + (top + ph / 2) * box.height / height,
        bubbles: true
      }));
    };
  }

  // ---- Table 1 ------------------------------------------------------------------------------

  function buildTable() {
    var table = document.getElementById('table1');
    var header = ['Condition', 'Best fitness', 'Best run', 'Runs', 'Mean final', 'SD'];
    var keys = ['condition', 'best_fitness', 'best_run', 'runs', 'mean', 'sd'];
    var row = document.createElement('tr');
    header.forEach(function (h) {
      var th = document.createElement('th');
      th.textContent = h;
      row.appendChild(th);
    });
    table.appendChild(row);
    data.table1.forEach(function (r) {
      var tr = document.createElement('tr');
      keys.forEach(function (k, i) {
        var td = document.createElement('td');
        td.textContent = r[k];
        if (i > 0) td.className = 'number';
        tr.appendChild(td);
      });
      table.appendChild(tr);
    });
  }

  // ---- start --------------------------------------------------------------------------------

  function embeddedNote() {
    var capped = data.conditions.filter(function (c) { return c.runs.length < c.runs_complete; });
    if (capped.length === 0)
      return 'It holds the best path of every complete run.';
    return 'It holds the best paths of the first ' + data.max_runs_per_condition +
           ' complete runs of each condition and of its best run (' +
           capped.map(function (c) {
             return c.name + ': ' + c.runs.length + ' of ' + c.runs_complete;
           }).join(', ') + '); the others are in the results folder\'s best_path.tsv files.';
  }

  // Replays every embedded run to its end (the same code as the slider) and lists each final
  // state in #sweep.
  function sweep() {
    var list = document.getElementById('sweep');
    data.conditions.forEach(function (condition, ci) {
      condition.runs.forEach(function (run, ri) {
        if (view.condition !== ci) selectCondition(ci, run.run);
        selectRun(ri);
        setStep(Infinity);
        var item = document.createElement('li');
        var s = window.viewerState;
        ['condition', 'run', 'step', 'steps', 'x', 'y', 'cells', 'fitness', 'fitnessExact']
            .forEach(function (key) {
              item.setAttribute('data-' + key.replace(/[A-Z]/g, function (ch) {
                return '-' + ch.toLowerCase();
              }), String(s[key]));
            });
        list.appendChild(item);
      });
    });
    stateElement.setAttribute('data-sweep', 'done');
  }

  function start() {
    var conditionSelect = document.getElementById('condition');
    data.conditions.forEach(function (c, i) {
      var option = document.createElement('option');
      option.value = String(i);
      option.textContent = c.name + ' (' + c.runs_complete + ' runs)';
      conditionSelect.appendChild(option);
    });
    document.getElementById('embedded-note').textContent = embeddedNote();
    conditionSelect.addEventListener('change', function () {
      selectCondition(Number(conditionSelect.value));
    });
    document.getElementById('run').addEventListener('change', function () {
      selectRun(Number(document.getElementById('run').value));
    });
    document.getElementById('play').addEventListener('click', play);
    document.getElementById('pause').addEventListener('click', pause);
    document.getElementById('step').addEventListener('input', function () {
      pause();
      setStep(Number(document.getElementById('step').value));
    });
    var speedSelect = document.getElementById('speed');
    speedSelect.addEventListener('change', function () {
      view.speed = Number(speedSelect.value);
    });
    buildCurves();
    buildTable();
    if (data.conditions.length === 0) {
      stateElement.setAttribute('data-ready', 'true');
      return;
    }
    var initial = 0;
    data.conditions.forEach(function (c, i) {
      if (c.name === options.cond) initial = i;
    });
    selectCondition(initial, options.run === undefined ? undefined : Number(options.run));
    publishLayout();
    if (options.sweep) sweep();
    if (options.step === 'end') setStep(Infinity);
    else if (options.step !== undefined) setStep(Number(options.step));
    if (options.speed === 'max' && view.run !== null)
      view.speed = Math.max(1, Math.ceil(selectedRun().x.length / 20));
    else if (options.speed !== undefined) view.speed = Math.max(1, Number(options.speed));
    if (options.hover !== undefined && pointAtGeneration) pointAtGeneration(Number(options.hover));
    if (options.autoplay) play();
  }

  start();
})();
