//! [`LinePlot`]: self-contained SVG line plots (no scripts, no external resources) for the
//! HTML report, and a small constraint-graph drawing with the executed path highlighted.
//!
//! Conventions: data coordinates are plotted with x to the right and y up; axes get
//! "nice" ticks (1, 2, 5 × 10^k); NaN points break a line; text is XML-escaped.

pub use crate::files::xml_escape;
use std::fmt::Write;

/// One named polyline.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Series {
    /// Legend name.
    pub name: String,
    /// (x, y) points.
    pub points: Vec<(f64, f64)>,
}

/// A shaded x interval with a label (the active controller).
#[derive(Clone, Debug, PartialEq)]
pub struct Band {
    /// Start (data x).
    pub x0: f64,
    /// End (data x).
    pub x1: f64,
    /// Label (tooltip).
    pub label: String,
}

/// A line plot.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LinePlot {
    /// Element id of the `<svg>` (its legend refers to it).
    pub id: String,
    /// Title.
    pub title: String,
    /// X axis label.
    pub x_label: String,
    /// Y axis label.
    pub y_label: String,
    /// Lines.
    pub series: Vec<Series>,
    /// Background bands.
    pub bands: Vec<Band>,
    /// Plot log10(y) (values ≤ 0 are skipped).
    pub log_y: bool,
    /// The x range, if fixed (otherwise the data's).
    pub x_range: Option<(f64, f64)>,
}

const PALETTE: [&str; 10] = [
    "#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
    "#bcbd22", "#17becf",
];

/// The colour of series `k`.
pub fn colour(k: usize) -> &'static str {
    PALETTE[k % PALETTE.len()]
}

/// The dash pattern of series `k` (solid for the first ten, then dashed, dotted, ...), so
/// that more series than colours stay told apart.
pub fn dash(k: usize) -> &'static str {
    ["none", "6 3", "2 2", "8 3 2 3"][(k / PALETTE.len()) % 4]
}

/// Nice tick values covering [lo, hi], about `n` of them.
pub fn nice_ticks(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    if !(lo.is_finite() && hi.is_finite()) || hi <= lo {
        return vec![lo];
    }
    let raw = (hi - lo) / n.max(1) as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * mag);
    let first = (lo / step).ceil() * step;
    let mut ticks = Vec::new();
    // Multiples of the step (no accumulated rounding).
    let mut i = 0.0;
    loop {
        let t = first + i * step;
        if t > hi + 1e-9 * step {
            break;
        }
        ticks.push(if t.abs() < 1e-9 * step { 0.0 } else { t });
        i += 1.0;
    }
    ticks
}

impl LinePlot {
    /// The plot as an `<svg class="plot">` element of `width` × `height` pixels; its
    /// `data-x0`/`data-x1` (data x range) and `data-left`/`data-width`/`data-top`/
    /// `data-height` (plot area, user units) let the page place a time cursor; every line
    /// is a `<path data-series="k">` titled with its series name. The legend is
    /// [`LinePlot::legend_html`].
    pub fn to_svg(&self, width: f64, height: f64) -> String {
        let (ml, mr, mt, mb) = (60.0, 16.0, 28.0, 40.0);
        let (pw, ph) = (width - ml - mr, height - mt - mb);
        let ty = |y: f64| {
            if self.log_y {
                if y > 0.0 {
                    y.log10()
                } else {
                    f64::NAN
                }
            } else {
                y
            }
        };
        let mut xr = (f64::INFINITY, f64::NEG_INFINITY);
        let mut yr = (f64::INFINITY, f64::NEG_INFINITY);
        for s in &self.series {
            for &(x, y) in &s.points {
                let y = ty(y);
                if x.is_finite() && y.is_finite() {
                    xr = (xr.0.min(x), xr.1.max(x));
                    yr = (yr.0.min(y), yr.1.max(y));
                }
            }
        }
        if !xr.0.is_finite() {
            xr = (0.0, 1.0);
            yr = (0.0, 1.0);
        }
        // A log plot shows at most 8 decades under its largest value.
        if self.log_y {
            yr.0 = yr.0.max(yr.1 - 8.0);
        }
        if let Some((x0, x1)) = self.x_range.filter(|r| r.0.is_finite() && r.1.is_finite()) {
            xr = (x0, x1);
        }
        if xr.1 - xr.0 < 1e-12 {
            xr.1 = xr.0 + 1.0;
        }
        if yr.1 - yr.0 < 1e-12 {
            yr = (yr.0 - 0.5, yr.1 + 0.5);
        }
        let sx = |x: f64| ml + (x - xr.0) / (xr.1 - xr.0) * pw;
        let sy = |y: f64| mt + ph - (y.max(yr.0) - yr.0) / (yr.1 - yr.0) * ph;
        let mut o = String::new();
        let _ = write!(
            o,
            r#"<svg xmlns="http://www.w3.org/2000/svg" id="{}" class="plot" width="100%" viewBox="0 0 {width} {height}" preserveAspectRatio="xMinYMin meet" font-family="sans-serif" font-size="11" data-x0="{}" data-x1="{}" data-left="{ml}" data-width="{pw}" data-top="{mt}" data-height="{ph}">"#,
            xml_escape(&self.id),
            xr.0,
            xr.1
        );
        let _ = write!(
            o,
            r#"<text x="{}" y="16" font-size="13" font-weight="bold">{}</text>"#,
            ml,
            xml_escape(&self.title)
        );
        for (k, b) in self.bands.iter().enumerate() {
            let (x0, x1) = (sx(b.x0.max(xr.0)), sx(b.x1.min(xr.1)));
            if x1 > x0 {
                let fill = if k % 2 == 0 { "#f2f2f2" } else { "#e6eef7" };
                let _ = write!(
                    o,
                    r#"<rect x="{x0:.1}" y="{mt}" width="{:.1}" height="{ph}" fill="{fill}"><title>{}</title></rect>"#,
                    x1 - x0,
                    xml_escape(&b.label)
                );
            }
        }
        let _ = write!(
            o,
            r##"<rect x="{ml}" y="{mt}" width="{pw}" height="{ph}" fill="none" stroke="#444"/>"##
        );
        for t in nice_ticks(xr.0, xr.1, 8) {
            let x = sx(t);
            let _ = write!(
                o,
                r##"<line x1="{x:.1}" y1="{:.1}" x2="{x:.1}" y2="{:.1}" stroke="#444"/><text x="{x:.1}" y="{:.1}" text-anchor="middle">{}</text>"##,
                mt + ph,
                mt + ph + 4.0,
                mt + ph + 16.0,
                fmt_tick(t)
            );
        }
        for t in nice_ticks(yr.0, yr.1, 6) {
            let y = sy(t);
            let label = if self.log_y {
                format!("1e{}", fmt_tick(t))
            } else {
                fmt_tick(t)
            };
            let _ = write!(
                o,
                r##"<line x1="{:.1}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="#ddd"/><text x="{:.1}" y="{:.1}" text-anchor="end">{}</text>"##,
                ml,
                ml + pw,
                ml - 4.0,
                y + 4.0,
                label
            );
        }
        let _ = write!(
            o,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">{}</text>"#,
            ml + pw / 2.0,
            height - 6.0,
            xml_escape(&self.x_label)
        );
        let _ = write!(
            o,
            r#"<text transform="translate(14 {:.1}) rotate(-90)" text-anchor="middle">{}</text>"#,
            mt + ph / 2.0,
            xml_escape(&self.y_label)
        );
        for (k, s) in self.series.iter().enumerate() {
            let mut d = String::new();
            let mut pen = false;
            for &(x, y) in &s.points {
                let y = ty(y);
                if x.is_finite() && y.is_finite() {
                    let _ = write!(
                        d,
                        "{}{:.1} {:.1} ",
                        if pen { "L" } else { "M" },
                        sx(x),
                        sy(y)
                    );
                    pen = true;
                } else {
                    pen = false;
                }
            }
            if !d.is_empty() {
                let _ = write!(
                    o,
                    r#"<path data-series="{k}" d="{}" fill="none" stroke="{}" stroke-dasharray="{}" stroke-width="1.3"><title>{}</title></path>"#,
                    d.trim_end(),
                    colour(k),
                    dash(k),
                    xml_escape(&s.name)
                );
            }
        }
        o.push_str("</svg>");
        o
    }

    /// The plot's legend: every series with a point, named in full, in its colour and dash
    /// (`<div class="legend" data-plot="id">`, one `<span data-series="k">` each; the
    /// page's script toggles a series by a click on its entry).
    pub fn legend_html(&self) -> String {
        let mut o = String::new();
        let _ = write!(
            o,
            r#"<div class="legend" data-plot="{}">"#,
            xml_escape(&self.id)
        );
        for (k, s) in self.series.iter().enumerate() {
            if s.points.is_empty() {
                continue;
            }
            let _ = write!(
                o,
                r#"<span class="entry" data-series="{k}" title="click to hide or show"><svg xmlns="http://www.w3.org/2000/svg" width="22" height="8"><line x1="1" y1="4" x2="21" y2="4" stroke="{}" stroke-width="2" stroke-dasharray="{}"/></svg>{}</span>"#,
                colour(k),
                dash(k),
                xml_escape(&s.name)
            );
        }
        o.push_str("</div>");
        o
    }
}

fn truncate(s: &str, n: usize) -> String {
    if s.chars().count() <= n {
        s.to_string()
    } else {
        let mut t: String = s.chars().take(n - 1).collect();
        t.push('…');
        t
    }
}

fn fmt_tick(t: f64) -> String {
    let s = format!("{t:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".to_string()
    } else {
        s.to_string()
    }
}

/// Draws the states of a graph on a circle (waypoint states smaller), with the visited
/// states filled and the executed sequence of states drawn as numbered arrows.
pub fn graph_svg(states: &[(String, bool)], visited: &[String], width: f64, height: f64) -> String {
    let n = states.len().max(1);
    let (cx, cy) = (width / 2.0, height / 2.0);
    let r = (width.min(height) / 2.0 - 60.0).max(40.0);
    let pos = |i: usize| {
        let a = -std::f64::consts::FRAC_PI_2 + 2.0 * std::f64::consts::PI * i as f64 / n as f64;
        (cx + r * a.cos(), cy + r * a.sin())
    };
    let index = |name: &str| states.iter().position(|(s, _)| s == name);
    let mut o = String::new();
    let _ = write!(
        o,
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" viewBox="0 0 {width} {height}" font-family="sans-serif" font-size="10"><defs><marker id="arrow" viewBox="0 0 10 10" refX="9" refY="5" markerWidth="7" markerHeight="7" orient="auto-start-reverse"><path d="M 0 0 L 10 5 L 0 10 z" fill="#d62728"/></marker></defs>"##
    );
    for (k, w) in visited.windows(2).enumerate() {
        if let (Some(a), Some(b)) = (index(&w[0]), index(&w[1])) {
            let ((x0, y0), (x1, y1)) = (pos(a), pos(b));
            let (dx, dy) = (x1 - x0, y1 - y0);
            let len = (dx * dx + dy * dy).sqrt().max(1e-9);
            let (ux, uy) = (dx / len, dy / len);
            // Curve a little to the left so back-and-forth steps do not overlap.
            let (mx, my) = ((x0 + x1) / 2.0 - uy * 18.0, (y0 + y1) / 2.0 + ux * 18.0);
            let _ = write!(
                o,
                r##"<path d="M {:.1} {:.1} Q {mx:.1} {my:.1} {:.1} {:.1}" fill="none" stroke="#d62728" stroke-width="2" marker-end="url(#arrow)"/><text x="{mx:.1}" y="{my:.1}" fill="#d62728" font-weight="bold">{}</text>"##,
                x0 + ux * 12.0,
                y0 + uy * 12.0,
                x1 - ux * 12.0,
                y1 - uy * 12.0,
                k + 1
            );
        }
    }
    for (i, (name, waypoint)) in states.iter().enumerate() {
        let (x, y) = pos(i);
        let was = visited.iter().any(|v| v == name);
        let fill = if was { "#ffd8a8" } else { "#ffffff" };
        let rad = if *waypoint { 7.0 } else { 11.0 };
        let anchor = if x < cx - 1.0 {
            "end"
        } else if x > cx + 1.0 {
            "start"
        } else {
            "middle"
        };
        let tx = x + if x < cx - 1.0 {
            -14.0
        } else if x > cx + 1.0 {
            14.0
        } else {
            0.0
        };
        let ty = if anchor != "middle" {
            y + 4.0
        } else if y < cy {
            y - 16.0
        } else {
            y + 22.0
        };
        let _ = write!(
            o,
            r##"<circle cx="{x:.1}" cy="{y:.1}" r="{rad}" fill="{fill}" stroke="#333"><title>{}</title></circle><text x="{tx:.1}" y="{ty:.1}" text-anchor="{anchor}">{}</text>"##,
            xml_escape(name),
            xml_escape(&truncate(name, 40))
        );
    }
    o.push_str("</svg>");
    o
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_nice_and_cover_the_range() {
        assert_eq!(
            nice_ticks(0.0, 10.0, 5),
            vec![0.0, 2.0, 4.0, 6.0, 8.0, 10.0]
        );
        // (0.021 + 0.013) / 6 = 0.00567: the smallest 1-2-5 step above it is 0.01.
        let t = nice_ticks(-0.013, 0.021, 6);
        assert!(t.first().unwrap() >= &-0.013 && t.last().unwrap() <= &0.021);
        assert_eq!(t.len(), 4);
        assert!((t[1] - t[0] - 0.01).abs() < 1e-12);
        assert_eq!(t[1], 0.0);
        // 0.7 / 7 = 0.1 exactly a nice step: at most 7 intervals.
        let t = nice_ticks(0.0, 0.7, 7);
        assert_eq!(t.len(), 8);
    }

    #[test]
    fn svg_is_escaped_and_breaks_on_nan() {
        let plot = LinePlot {
            title: "a < b & c".into(),
            series: vec![Series {
                name: "x\"y".into(),
                points: vec![(0.0, 1.0), (1.0, f64::NAN), (2.0, 3.0), (3.0, 4.0)],
            }],
            ..Default::default()
        };
        let svg = plot.to_svg(600.0, 300.0);
        assert!(svg.contains("a &lt; b &amp; c") && svg.contains("x&quot;y"));
        // Two sub-paths: M at the first point and M again after the NaN.
        let d = svg.split(" d=\"").nth(1).unwrap();
        let d = &d[..d.find('"').unwrap()];
        assert_eq!(d.matches('M').count(), 2);
        assert_eq!(d.matches('L').count(), 1);
    }
}
