// smctune report, part 2 of 2: the SVG figures (d3 version 3), added to the renderers of part 1
// (report_core.js): scatter, ranked bars, box plots, parallel coordinates, gains within bounds.
(function (S) {
  'use strict';

  var W = S.W, H = S.H, M = S.M, fmt = S.fmt, el = S.el, legend = S.legend, scale = S.scale;
  var ticks = S.ticks, finite = S.finite, frame = S.frame, axes = S.axes, showTip = S.showTip;
  var hideTip = S.hideTip, marker = S.marker, viewsFigure = S.viewsFigure;

  // ---- scatter ------------------------------------------------------------------------------

  // zoom: {x_axis, y_axis} chosen by dragging a rectangle (onZoom), null for the view's own axes.
  function scatterView(plot, v, fig, zoom, onZoom) {
    var w = W - M.left - M.right, h = H - M.top - M.bottom;
    var xa = zoom ? zoom.x_axis : v.x_axis, ya = zoom ? zoom.y_axis : v.y_axis;
    var svg = frame(plot, H);
    var g = svg.append('g').attr('transform', 'translate(' + M.left + ',' + M.top + ')');
    var x = scale(xa, [0, w]), y = scale(ya, [h, 0]);
    axes(g, x, y, xa, ya, w, h, v.x_label, v.y_label);
    var clip = 'clip-' + fig.id + '-' + Math.random().toString(36).slice(2);
    svg.append('clipPath').attr('id', clip).append('rect').attr('width', w).attr('height', h)
        .attr('transform', 'translate(' + M.left + ',' + M.top + ')');
    var area = svg.append('g').attr('clip-path', 'url(#' + clip + ')')
        .append('g').attr('transform', 'translate(' + M.left + ',' + M.top + ')');
    // Drag a rectangle to zoom into it, double-click to go back (under the points, which keep
    // their hover).
    var brush = d3.svg.brush().x(x).y(y).on('brushend', function () {
      if (brush.empty()) return;
      var e = brush.extent();
      onZoom({x_axis: {lo: e[0][0], hi: e[1][0], log: xa.log},
              y_axis: {lo: e[0][1], hi: e[1][1], log: ya.log}});
    });
    area.append('g').attr('class', 'smc-brush').call(brush);
    svg.on('dblclick', function () { onZoom(null); });
    (v.lines || []).forEach(function (ln) {
      var p = area.append('line').attr('class', 'smc-ref');
      if (ln.kind === 'diagonal') {
        var lo = Math.max(xa.lo, ya.lo), hi = Math.min(xa.hi, ya.hi);
        p.attr('x1', x(lo)).attr('y1', y(lo)).attr('x2', x(hi)).attr('y2', y(hi));
      } else if (ln.kind === 'h') {
        p.attr('x1', 0).attr('x2', w).attr('y1', y(ln.value)).attr('y2', y(ln.value));
      } else {
        p.attr('y1', 0).attr('y2', h).attr('x1', x(ln.value)).attr('x2', x(ln.value));
      }
    });
    var layers = v.series.map(function (s) {
      var layer = area.append('g').style('fill', s.marker === 'ring' ? 'none' : s.color)
          .style('stroke', s.color);
      s.points.forEach(function (p, k) {
        if (p[0] === null || p[1] === null || !finite(x(p[0])) || !finite(y(p[1]))) return;
        var node = layer.append('g').attr('class', 'smc-point')
            .attr('transform', 'translate(' + x(p[0]) + ',' + y(p[1]) + ')');
        marker(node, s.marker, s.size || 3).style('stroke-width', s.marker === 'ring' ? 2.5 : 1);
        if (s.labels) node.append('text').attr('x', 6).attr('y', 4).attr('class', 'smc-ptlabel')
            .style('stroke', 'none').style('fill', '#333').text(s.labels[k]);
        var text = s.tips ? s.tips[k] : s.name + ': ' + fmt(p[0]) + ', ' + fmt(p[1]);
        node.on('mousemove', function () { showTip(d3.event, text); }).on('mouseout', hideTip);
      });
      return layer;
    });
    return {svg: svg, layers: layers};
  }

  function seriesItems(v) {
    return v.series.map(function (s) { return {name: s.name, color: s.color}; });
  }

  function scatter(plot, spec, fig) { viewsFigure(plot, spec, fig, scatterView, seriesItems); }

  // ---- horizontal bars (ranked) --------------------------------------------------------------

  function barsView(plot, v) {
    var rowH = 22, h = Math.max(80, v.bars.length * rowH);
    var left = 130, w = W - left - M.right;
    var svg = frame(plot, h + M.top + M.bottom);
    var g = svg.append('g').attr('transform', 'translate(' + left + ',' + M.top + ')');
    var x = scale(v.x_axis, [0, w]);
    var y = function (i) { return i * rowH + rowH / 2; };
    g.append('g').attr('class', 'smc-axis').attr('transform', 'translate(0,' + h + ')')
        .call(d3.svg.axis().scale(x).orient('bottom').tickValues(ticks(x, v.x_axis)).tickFormat(fmt));
    g.append('text').attr('class', 'smc-label').attr('x', w / 2).attr('y', h + 38)
        .attr('text-anchor', 'middle').text(v.x_label);
    var x0 = x(v.x_axis.lo <= 0 && v.x_axis.hi >= 0 ? 0 : v.x_axis.lo);
    g.append('line').attr('class', 'smc-ref').attr('x1', x0).attr('x2', x0).attr('y1', 0).attr('y2', h);
    var layer = g.append('g');
    v.bars.forEach(function (b, i) {
      var row = layer.append('g').attr('class', 'smc-point');
      row.append('text').attr('x', -8).attr('y', y(i) + 4).attr('text-anchor', 'end')
          .attr('class', 'smc-ptlabel').text(b.name);
      if (b.value === null) {
        row.append('text').attr('x', 4).attr('y', y(i) + 4).attr('class', 'smc-ptlabel')
            .text(b.missing || 'n/a');
        return;
      }
      var a = x(b.value);
      row.append('rect').attr('x', Math.min(a, x0)).attr('y', y(i) - 7)
          .attr('width', Math.max(1, Math.abs(a - x0))).attr('height', 14)
          .style('fill', b.color || '#4c78a8');
      if (b.err) {
        var lo = x(Math.max(v.x_axis.lo, b.value - b.err)), hi = x(Math.min(v.x_axis.hi, b.value + b.err));
        row.append('line').attr('class', 'smc-err').attr('x1', lo).attr('x2', hi)
            .attr('y1', y(i)).attr('y2', y(i));
      }
      var text = b.tip || b.name + ': ' + fmt(b.value) + (b.err ? ' \u00b1 ' + fmt(b.err) : '');
      row.on('mousemove', function () { showTip(d3.event, text); }).on('mouseout', hideTip);
    });
    return {svg: svg, layers: []};
  }

  function bars(plot, spec, fig) { viewsFigure(plot, spec, fig, barsView, null); }

  // ---- box plots ------------------------------------------------------------------------------

  function box(plot, spec, fig) {
    var n = spec.panels.length, gap = 90;
    var pw = (W - M.left - M.right - gap * (n - 1)) / n, h = H - M.top - M.bottom;
    var svg = frame(plot, H);
    spec.panels.forEach(function (p, k) {
      var g = svg.append('g').attr('transform',
          'translate(' + (M.left + k * (pw + gap)) + ',' + M.top + ')');
      var y = scale(p.y_axis, [h, 0]);
      var x = d3.scale.ordinal().domain(p.boxes.map(function (b) { return b.name; }))
          .rangeBands([0, pw], 0.35);
      g.append('g').attr('class', 'smc-axis').attr('transform', 'translate(0,' + h + ')')
          .call(d3.svg.axis().scale(x).orient('bottom'));
      g.append('g').attr('class', 'smc-axis')
          .call(d3.svg.axis().scale(y).orient('left').tickValues(ticks(y, p.y_axis)).tickFormat(fmt));
      g.append('text').attr('class', 'smc-label').attr('transform', 'rotate(-90)')
          .attr('x', -h / 2).attr('y', -60).attr('text-anchor', 'middle').text(p.y_label);
      p.boxes.forEach(function (b) {
        var bx = x(b.name), bw = x.rangeBand(), c = bx + bw / 2;
        var node = g.append('g').attr('class', 'smc-point');
        node.append('line').attr('class', 'smc-whisker').attr('x1', c).attr('x2', c)
            .attr('y1', y(b.whisker_low)).attr('y2', y(b.whisker_high));
        [b.whisker_low, b.whisker_high].forEach(function (v) {
          node.append('line').attr('class', 'smc-whisker').attr('x1', c - bw / 4)
              .attr('x2', c + bw / 4).attr('y1', y(v)).attr('y2', y(v));
        });
        node.append('rect').attr('x', bx).attr('width', bw).attr('y', y(b.q3))
            .attr('height', Math.max(1, y(b.q1) - y(b.q3))).attr('class', 'smc-box')
            .style('fill', b.color);
        node.append('line').attr('class', 'smc-median').attr('x1', bx).attr('x2', bx + bw)
            .attr('y1', y(b.median)).attr('y2', y(b.median));
        b.outliers.forEach(function (o) {
          node.append('circle').attr('cx', c).attr('cy', y(o)).attr('r', 2.5)
              .attr('class', 'smc-outlier');
        });
        var text = b.name + ' (' + b.n + ' samples): median ' + fmt(b.median) + ', Q1 ' +
            fmt(b.q1) + ', Q3 ' + fmt(b.q3) + ', whiskers ' + fmt(b.whisker_low) + ' .. ' +
            fmt(b.whisker_high) + ', ' + b.outliers.length + ' beyond';
        node.on('mousemove', function () { showTip(d3.event, text); }).on('mouseout', hideTip);
      });
      g.append('text').attr('class', 'smc-label').attr('x', pw / 2).attr('y', h + 38)
          .attr('text-anchor', 'middle').text(p.title);
    });
  }

  // ---- parallel coordinates -----------------------------------------------------------------

  function parallel(plot, spec, fig) {
    var h = H - M.top - M.bottom, left = 40, w = W - left - M.right;
    var svg = frame(plot, H);
    var g = svg.append('g').attr('transform', 'translate(' + left + ',' + M.top + ')');
    var n = spec.axes.length;
    var xs = function (i) { return n > 1 ? i * w / (n - 1) : w / 2; };
    var ys = spec.axes.map(function (a) { return scale(a, [h, 0]).clamp(true); });
    var path = function (v) {
      var d = '';
      v.forEach(function (val, i) {
        if (val === null || !finite(ys[i](val))) return;
        d += (d ? 'L' : 'M') + xs(i).toFixed(1) + ',' + ys[i](val).toFixed(1);
      });
      return d || 'M0,0';
    };
    var color = d3.scale.linear().domain([0, 1]).range(['#2c7bb6', '#fdae61']);
    var bg = g.append('g').attr('class', 'smc-lines');
    spec.lines.forEach(function (l) {
      bg.append('path').attr('d', path(l.v)).style('stroke', color(l.c)).attr('class', 'smc-pline');
    });
    var layers = [bg];
    (spec.highlights || []).forEach(function (hl) {
      var layer = g.append('g');
      layer.append('path').attr('d', path(hl.v)).style('stroke', hl.color)
          .style('stroke-width', hl.width || 3).style('fill', 'none')
          .style('stroke-dasharray', hl.dash ? '6,3' : null);
      layer.on('mousemove', function () { showTip(d3.event, hl.tip || hl.name); }).on('mouseout', hideTip);
      layers.push(layer);
    });
    spec.axes.forEach(function (a, i) {
      var ag = g.append('g').attr('class', 'smc-axis').attr('transform', 'translate(' + xs(i) + ',0)');
      ag.call(d3.svg.axis().scale(ys[i]).orient('left').tickValues([a.lo, a.hi]).tickFormat(fmt));
      ag.append('text').attr('y', h + 16).attr('text-anchor', 'middle').attr('class', 'smc-ptlabel')
          .text(a.name);
    });
    var items = [{name: spec.lines_label, color: '#2c7bb6'}].concat((spec.highlights || []).map(
        function (hl) { return {name: hl.name, color: hl.color, dash: hl.dash}; }));
    legend(fig.querySelector('.smc-controls'), items, function (i, on) {
      layers[i].style('display', on ? null : 'none');
    });
  }

  // ---- gains against their bounds -----------------------------------------------------------

  function bounds(plot, spec, fig) {
    var rowH = 26, h = spec.rows.length * rowH, left = 130, w = W - left - 90;
    var svg = frame(plot, h + 30);
    var g = svg.append('g').attr('transform', 'translate(' + left + ',10)');
    var layers = spec.marks.map(function () { return g.append('g'); });
    spec.rows.forEach(function (r, i) {
      var y = i * rowH + rowH / 2;
      var x = scale({lo: r.lo, hi: r.hi, log: r.log}, [0, w]).clamp(true);
      g.append('text').attr('x', -8).attr('y', y + 4).attr('text-anchor', 'end')
          .attr('class', 'smc-ptlabel').text(r.name);
      g.append('line').attr('class', 'smc-track').attr('x1', 0).attr('x2', w).attr('y1', y).attr('y2', y);
      g.append('text').attr('x', 0).attr('y', y - 6).attr('class', 'smc-bound').text(fmt(r.lo));
      g.append('text').attr('x', w).attr('y', y - 6).attr('text-anchor', 'end')
          .attr('class', 'smc-bound').text(fmt(r.hi) + (r.log ? ' (log)' : ''));
      spec.marks.forEach(function (m, k) {
        var v = r.values[k];
        if (v === null || !finite(x(v))) return;
        var node = layers[k].append('g').attr('class', 'smc-point')
            .attr('transform', 'translate(' + x(v) + ',' + y + ')');
        marker(node, m.marker, 5).style('fill', m.marker === 'ring' ? 'none' : m.color)
            .style('stroke', m.color).style('stroke-width', 2);
        var text = r.name + ' ' + m.name + ': ' + fmt(v) + ' (bounds ' + fmt(r.lo) + ' .. ' + fmt(r.hi) + ')';
        node.on('mousemove', function () { showTip(d3.event, text); }).on('mouseout', hideTip);
      });
    });
    legend(fig.querySelector('.smc-controls'), spec.marks, function (i, on) {
      layers[i].style('display', on ? null : 'none');
    });
  }

  S.renderers.scatter = scatter;
  S.renderers.bars = bars;
  S.renderers.box = box;
  S.renderers.parallel = parallel;
  S.renderers.bounds = bounds;
})(window.smctuneFigures);
