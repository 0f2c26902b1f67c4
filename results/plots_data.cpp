// Plot data: the column table, min/max decimation, the table text, and the one gnuplot quoting
// function (results/plots.hpp).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "core/math.hpp"

#include "results/plots.hpp"

namespace smctune {

int PlotColumn(const std::string& name) {
  for (std::size_t i = 0; i < kPlotColumns.size(); ++i)
    if (kPlotColumns[i] == name) return static_cast<int>(i) + 1;
  throw std::logic_error("unknown plot column " + name);
}

std::string PlotUnit(PlotQuantity q, const SignalUnits& units) {
  switch (q) {
    case PlotQuantity::kTime:
      return units.t_unit;
    case PlotQuantity::kX1:
      return units.x1_unit;
    case PlotQuantity::kX2:
      return units.x2_unit;
    case PlotQuantity::kU:
      return units.u_unit;
    case PlotQuantity::kD:
      return units.DUnit();
  }
  return {};  // unreachable: the switch names every quantity
}

// One whitespace-free token (the table's columns are split at whitespace): a space or a
// newline in a unit ("N m") becomes '_'.
std::string PlotColumnHeader(const PlotColumnDef& c, const SignalUnits& units) {
  std::string unit = PlotUnit(c.unit, units);
  for (char& ch : unit)
    if (std::isspace(static_cast<unsigned char>(ch))) ch = '_';
  return std::string(c.name) + "[" + unit + "]";
}

std::string PlotAxis(const std::string& symbol, PlotQuantity q, const SignalUnits& units) {
  const std::string u = PlotUnit(q, units);
  return u.empty() ? symbol : symbol + " (" + u + ")";
}

std::vector<std::size_t> MinMaxRows(const std::vector<std::vector<double>>& columns,
                                    std::size_t dense_head, std::size_t bin) {
  std::vector<std::size_t> rows;
  const std::size_t n = columns.empty() ? 0 : columns[0].size();
  if (n == 0) return rows;
  if (bin < 1) bin = 1;
  const std::size_t head = std::min(dense_head, n);
  for (std::size_t i = 0; i < head; ++i) rows.push_back(i);
  for (std::size_t b = head; b < n; b += bin) {
    const std::size_t e = std::min(n, b + bin);
    const std::size_t first_of_bin = rows.size();
    for (const std::vector<double>& col : columns) {
      std::size_t imin = n, imax = n;
      for (std::size_t k = b; k < e; ++k) {
        const double x = col[k];
        if (std::isnan(x)) continue;
        if (imin == n || x < col[imin]) imin = k;
        if (imax == n || x > col[imax]) imax = k;
      }
      if (imin < n) rows.push_back(imin);
      if (imax < n) rows.push_back(imax);
    }
    std::sort(rows.begin() + static_cast<std::ptrdiff_t>(first_of_bin), rows.end());
    rows.erase(std::unique(rows.begin() + static_cast<std::ptrdiff_t>(first_of_bin), rows.end()),
               rows.end());
  }
  if (rows.back() != n - 1) rows.push_back(n - 1);
  return rows;
}

std::string PlotTableText(const std::vector<std::string>& header,
                          const std::vector<std::vector<double>>& columns,
                          const std::vector<std::size_t>& rows) {
  std::string out = "#";
  for (const std::string& h : header) out += " " + h;
  out += "\n";
  char buf[64];
  for (std::size_t i : rows) {
    for (std::size_t c = 0; c < columns.size(); ++c) {
      // gnuplot reads "nan" as missing data; keep every row the same width.
      std::snprintf(buf, sizeof buf, c == 0 ? "%.9g" : " %.9g", columns[c][i]);
      out += buf;
    }
    out += "\n";
  }
  return out;
}

std::vector<std::pair<std::string, std::vector<double>>> ParsePlotTable(const std::string& text,
                                                                        const std::string& what) {
  std::vector<std::pair<std::string, std::vector<double>>> cols;
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line) || line.rfind("#", 0) != 0)
    throw InputError(what + " line 1: no \"# NAME[UNIT] ...\" header");
  std::istringstream head(line.substr(1));
  for (std::string tok; head >> tok;)
    cols.emplace_back(tok.substr(0, tok.find('[')), std::vector<double>());
  for (long n = 2; std::getline(in, line); ++n) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream row(line);
    std::size_t c = 0;
    for (std::string tok; row >> tok; ++c) {
      char* end = nullptr;
      const double v = std::strtod(tok.c_str(), &end);
      if (c >= cols.size() || end == tok.c_str() || *end != '\0')
        throw InputError(what + " line " + std::to_string(n) + ": \"" + tok +
                         "\" is not a number " + "of one of the " + std::to_string(cols.size()) +
                         " columns");
      cols[c].second.push_back(v);
    }
    if (c != cols.size())
      throw InputError(what + " line " + std::to_string(n) + ": " + std::to_string(c) +
                       " values, the header has " + std::to_string(cols.size()));
  }
  return cols;
}

std::vector<std::vector<double>> PlotColumnsOf(const std::vector<Sample>& samples) {
  std::vector<std::vector<double>> cols(std::size(kPlotColumnTable));
  for (auto& c : cols) c.reserve(samples.size());
  for (const Sample& s : samples) {
    const double v[] = {s.t, s.x1, s.x2, s.r,     s.v,     s.xd,       s.e1,         s.e2,
                        s.u, s.s,  s.d,  s.d_hat, s.r_dot, s.x1 - s.r, s.d_hat - s.d};
    static_assert(std::size(v) == std::size(kPlotColumnTable), "one value per column");
    for (std::size_t c = 0; c < cols.size(); ++c) cols[c].push_back(v[c]);
  }
  return cols;
}

std::vector<std::size_t> PlotDataRows(const std::vector<Sample>& samples) {
  return MinMaxRows(PlotColumnsOf(samples));
}

std::string PlotDataText(const std::vector<Sample>& samples, const SignalUnits& units) {
  std::vector<std::string> header;
  for (const PlotColumnDef& c : kPlotColumnTable) header.push_back(PlotColumnHeader(c, units));
  const auto cols = PlotColumnsOf(samples);
  return PlotTableText(header, cols, MinMaxRows(cols));
}

std::string GnuplotQuote(const std::string& s) {
  // A single-quoted gnuplot string: gnuplot expands backquotes (a shell command) inside
  // double-quoted strings, but nothing inside single-quoted ones, where only '' stands for '.
  std::string q = "'";
  char buf[8];
  for (char ch : s) {
    const auto u = static_cast<unsigned char>(ch);
    if (ch == '\'') {
      q += "''";
    } else if (u < 0x20 || u == 0x7f) {
      // Shown as text (a backslash is literal here): \n, \t, \r or \xHH.
      q += '\\';
      if (ch == '\n') {
        q += 'n';
      } else if (ch == '\t') {
        q += 't';
      } else if (ch == '\r') {
        q += 'r';
      } else {
        std::snprintf(buf, sizeof buf, "x%02x", u);
        q += buf;
      }
    } else {
      q += ch;
    }
  }
  return q + "'";
}

}  // namespace smctune
