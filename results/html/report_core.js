// smctune report, part 1 of 2: shared helpers, time series (dygraphs) and the start-up. The page
// (written by results/html_page.cpp) holds one <figure class="smc-figure" id=ID> per figure,
// with an empty <div class="smc-plot">, and a JSON block #smctune-data:
//   {"tables": {TID: {COLUMN: [numbers or null]}}, "figures": {ID: SPEC}}
// SPEC.kind selects a renderer of window.smctuneFigures.renderers (report_svg.js adds the SVG
// ones); the spec layouts are documented in results/html_report.hpp. Time series are drawn with
// dygraphs (zoom by dragging, double-click to reset, hover for values), the other figures with d3
// (version 3) as SVG. Every legend entry toggles its series. Numbers shown have at most 4
// significant digits (fmt). The two parts are served as one file, smctune-report.js.
//
// When every figure is drawn, window.smctuneReport = {figures, rendered, failed} tells a test
// (tests/test_report_browser.cpp) how it went; an error in a renderer is reported on the console
// and leaves that figure marked data-failed.
(function () {
  'use strict';

  var W = 860;   // plot width in CSS pixels
  var H = 320;   // plot height
  var M = {top: 12, right: 24, bottom: 48, left: 78};

  // At most 4 significant digits, no trailing zeros; exponent form outside [1e-3, 1e5).
  function fmt(v) {
    if (v === null || v === undefined || typeof v !== 'number' || !isFinite(v)) return 'n/a';
    if (v === 0) return '0';
    var a = Math.abs(v);
    if (a >= 1e-3 && a < 1e5) return String(Number(v.toPrecision(4)));
    var s = v.toExponential(3).split('e');
    return String(Number(s[0])) + 'e' + s[1];
  }

  function el(tag, cls, parent, text) {
    var e = document.createElement(tag);
    if (cls) e.className = cls;
    if (text !== undefined) e.textContent = text;
    if (parent) parent.appendChild(e);
    return e;
  }

  // A legend of toggles: items [{name, color, dash}], onToggle(index, visible).
  function legend(parent, items, onToggle) {
    var box = el('div', 'smc-legend', parent);
    items.forEach(function (it, i) {
      var b = el('button', 'smc-key', box);
      b.type = 'button';
      var sw = el('span', 'smc-swatch', b);
      sw.style.borderColor = it.color;
      if (it.dash) sw.style.borderTopStyle = 'dashed';
      el('span', null, b, it.name);
      b.addEventListener('click', function () {
        var off = b.classList.toggle('smc-off');
        onToggle(i, !off);
      });
    });
    return box;
  }

  // A <select> over views (each with a label); onPick(index). Returns nothing without choices.
  function chooser(parent, views, initial, onPick) {
    if (views.length < 2) return;
    var wrap = el('label', 'smc-choose', parent, 'show: ');
    var s = el('select', null, wrap);
    views.forEach(function (v, i) {
      var o = el('option', null, s, v.label);
      o.value = String(i);
    });
    s.value = String(initial);
    s.addEventListener('change', function () { onPick(Number(s.value)); });
  }

  // ---- time series (dygraphs) -------------------------------------------------------------

  var groups = {};  // synchronised x ranges: group name -> [dygraph]

  // Rows [x, y_line0, y_line1, ...] over the union of the lines' x values; a step line keeps
  // its last value between its own points (a step function), other lines are null there.
  function mergeLines(tables, lines) {
    var xs = [];
    var cols = lines.map(function (ln) {
      var t = tables[ln.table];
      if (!t || !t[ln.x] || !t[ln.y]) throw new Error('table ' + ln.table + ' lacks ' + ln.x + '/' + ln.y);
      var m = {};
      t[ln.x].forEach(function (x, k) {
        if (x === null) return;
        if (!(x in m)) xs.push(x);
        m[x] = t[ln.y][k];
      });
      return {map: m, xs: t[ln.x].filter(function (x) { return x !== null; })};
    });
    var seen = {};
    xs = xs.filter(function (x) { if (seen[x]) return false; seen[x] = true; return true; });
    xs.sort(function (a, b) { return a - b; });
    var last = lines.map(function () { return null; });
    var ends = cols.map(function (c) {
      return c.xs.length ? [Math.min.apply(null, c.xs), Math.max.apply(null, c.xs)] : [1, 0];
    });
    return xs.map(function (x) {
      var row = [x];
      lines.forEach(function (ln, i) {
        var v = cols[i].map[x];
        if (v === undefined) v = null;
        if (ln.step) {
          if (v !== null) last[i] = v;
          else if (x >= ends[i][0] && x <= ends[i][1]) v = last[i];
        }
        row.push(v);
      });
      return row;
    });
  }

  // dygraphs inserts xlabel and ylabel as HTML: they are names and units, shown as text.
  function escapeHtml(text) {
    return String(text).replace(/[&<>"']/g, function (c) {
      return {'&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;', "'": '&#39;'}[c];
    });
  }

  function series(plot, spec, fig, tables) {
    var rows = mergeLines(tables, spec.lines);
    if (rows.length === 0) {  // dygraphs refuses an empty table; say so instead
      el('p', 'smc-note', plot, 'no data to draw');
      return;
    }
    var labels = [spec.x_label].concat(spec.lines.map(function (l) { return l.name; }));
    var per = {};
    spec.lines.forEach(function (l) {
      per[l.name] = {
        strokeWidth: l.points ? 0 : (l.width || 1.5),
        drawPoints: !!l.points,
        pointSize: l.points ? 1.5 : 1,
        stepPlot: !!l.step,
        strokePattern: l.dash ? [6, 3] : null
      };
    });
    var holder = el('div', 'smc-dygraph', plot);
    var values = el('div', 'smc-values', plot);
    var g = new Dygraph(holder, rows, {
      labels: labels,
      colors: spec.lines.map(function (l) { return l.color; }),
      series: per,
      xlabel: escapeHtml(spec.x_label),
      ylabel: escapeHtml(spec.y_label),
      width: W,
      height: spec.height || H,
      connectSeparatedPoints: true,
      labelsDiv: values,
      legend: 'follow',
      labelsSeparateLines: true,
      axes: {
        x: {logscale: !!spec.log_x, valueFormatter: fmt, axisLabelFormatter: fmt},
        y: {logscale: !!spec.log_y, valueFormatter: fmt, axisLabelFormatter: fmt,
            valueRange: spec.y_axis ? [spec.y_axis.lo, spec.y_axis.hi] : null}
      },
      drawCallback: function (me, initial) {
        if (initial || !spec.group) return;
        var range = me.xAxisRange();
        (groups[spec.group] || []).forEach(function (other) {
          if (other === me) return;
          var r = other.xAxisRange();
          if (r[0] !== range[0] || r[1] !== range[1]) other.updateOptions({dateWindow: range});
        });
      }
    });
    if (spec.group) (groups[spec.group] = groups[spec.group] || []).push(g);
    legend(fig.querySelector('.smc-controls'), spec.lines.map(function (l) {
      return {name: l.name, color: l.color, dash: l.dash};
    }), function (i, on) { g.setVisibility(i, on); });
  }

  // ---- SVG helpers (d3 v3) ------------------------------------------------------------------

  function scale(axis, range) {
    var s = axis.log ? d3.scale.log() : d3.scale.linear();
    return s.domain([axis.lo, axis.hi]).range(range);
  }

  // Ticks of a scale: a log axis keeps the 1, 2, 5 multiples when it has more than ~8.
  function ticks(s, axis) {
    var t = s.ticks(6);
    if (axis.log && t.length > 8) {
      var f = t.filter(function (v) {
        var m = Math.round(v / Math.pow(10, Math.floor(Math.log(v) / Math.LN10 + 1e-9)));
        return m === 1 || m === 2 || m === 5;
      });
      if (f.length >= 2) return f;
      var step = Math.ceil(t.length / 6);
      t = t.filter(function (v, i) { return i % step === 0; });
    }
    if (t.length < 2) t = [axis.lo, axis.hi];  // a log axis within one decade may have none
    return t;
  }

  // A coordinate the SVG can take (a log scale maps 0 and below to NaN).
  function finite(v) { return typeof v === 'number' && isFinite(v); }

  function frame(plot, height) {
    var svg = d3.select(plot).append('svg')
        .attr('width', W).attr('height', height).attr('class', 'smc-svg');
    return svg;
  }

  function axes(g, x, y, xa, ya, w, h, xl, yl) {
    g.append('g').attr('class', 'smc-axis').attr('transform', 'translate(0,' + h + ')')
        .call(d3.svg.axis().scale(x).orient('bottom').tickValues(ticks(x, xa)).tickFormat(fmt));
    g.append('g').attr('class', 'smc-axis')
        .call(d3.svg.axis().scale(y).orient('left').tickValues(ticks(y, ya)).tickFormat(fmt));
    g.append('text').attr('class', 'smc-label').attr('x', w / 2).attr('y', h + 38)
        .attr('text-anchor', 'middle').text(xl);
    g.append('text').attr('class', 'smc-label').attr('transform', 'rotate(-90)')
        .attr('x', -h / 2).attr('y', -60).attr('text-anchor', 'middle').text(yl);
  }

  var tip = null;
  function showTip(ev, text) {
    if (!tip) tip = el('div', 'smc-tip', document.body);
    tip.textContent = text;
    tip.style.display = 'block';
    tip.style.left = (ev.pageX + 12) + 'px';
    tip.style.top = (ev.pageY + 12) + 'px';
  }
  function hideTip() { if (tip) tip.style.display = 'none'; }

  function marker(sel, m, size) {
    if (m === 'square' || m === 'diamond') {
      return sel.append('rect').attr('x', -size).attr('y', -size)
          .attr('width', 2 * size).attr('height', 2 * size)
          .attr('transform', m === 'diamond' ? 'rotate(45)' : null);
    }
    return sel.append('circle').attr('r', size);
  }

  // A figure with a selector over views (each with a label) and, optionally, a legend of its
  // series: draw(plot, view, fig, zoom, onZoom) returns {layers: [d3 selection per series]};
  // onZoom(z) draws the view again with the axes z (null: its own).
  function viewsFigure(plot, spec, fig, draw, legendItems) {
    var views = spec.views, current = spec.initial || 0, hidden = {}, zoom = null;
    var controls = fig.querySelector('.smc-controls');
    var drawn = null, note = el('div', 'smc-note', fig.querySelector('.smc-plot-notes'));
    function render() {
      plot.innerHTML = '';
      drawn = draw(plot, views[current], fig, zoom, function (z) { zoom = z; render(); });
      (drawn.layers || []).forEach(function (l, i) { l.style('display', hidden[i] ? 'none' : null); });
      note.textContent = views[current].note || '';
    }
    chooser(controls, views, current, function (i) { current = i; zoom = null; render(); });
    if (legendItems) {
      legend(controls, legendItems(views[0]), function (i, on) {
        hidden[i] = !on;
        if (drawn && drawn.layers[i]) drawn.layers[i].style('display', on ? null : 'none');
      });
    }
    render();
  }

  var renderers = {series: series};

  function main() {
    var data = JSON.parse(document.getElementById('smctune-data').textContent);
    var figs = document.querySelectorAll('figure.smc-figure');
    var result = {figures: figs.length, rendered: 0, failed: []};
    Array.prototype.forEach.call(figs, function (fig) {
      var spec = data.figures[fig.id];
      try {
        if (!spec || !renderers[spec.kind]) throw new Error('no renderer for ' + fig.id);
        renderers[spec.kind](fig.querySelector('.smc-plot'), spec, fig, data.tables);
        fig.setAttribute('data-rendered', '1');
        result.rendered += 1;
      } catch (e) {
        fig.setAttribute('data-failed', String(e.message || e));
        result.failed.push(fig.id);
        console.error('smctune report: figure ' + fig.id + ': ' + (e.stack || e));
      }
    });
    window.smctuneReport = result;
  }

  window.smctuneFigures = {
    W: W, H: H, M: M, fmt: fmt, el: el, legend: legend, scale: scale, ticks: ticks,
    finite: finite, frame: frame, axes: axes, showTip: showTip, hideTip: hideTip,
    marker: marker, viewsFigure: viewsFigure, renderers: renderers
  };
  // After the rest of the file (report_svg.js) has added its renderers.
  if (document.readyState === 'loading') document.addEventListener('DOMContentLoaded', main);
  else setTimeout(main, 0);
})();
