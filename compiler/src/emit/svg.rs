//! [`to_svg`]: the graph drawn as SVG from the in-process [`super::layout`]; grasp states
//! as ellipses, waypoint states as hexagons (the paper's Fig. 3), edges as straight lines
//! labelled with the grasp they change, loops as small arcs. Deterministic (fixed
//! one-decimal coordinates).

use std::fmt::Write;

use agimus_runtime::files::xml_escape;

use super::layout::layered_layout;
use super::Compiled;

/// The graph as an SVG document.
pub fn to_svg(compiled: &Compiled) -> String {
    let g = &compiled.graph;
    let layout = layered_layout(g);
    let mut out = String::new();
    let _ = writeln!(
        out,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{:.1}\" height=\"{:.1}\" viewBox=\"0 0 {:.1} {:.1}\" font-family=\"Helvetica, Arial, sans-serif\">",
        layout.width, layout.height, layout.width, layout.height
    );
    let _ = writeln!(out, "<title>{}</title>", xml_escape(&compiled.task.name));
    out.push_str("<g stroke=\"#555\" stroke-width=\"1\" fill=\"none\">\n");
    for e in &layout.edges {
        let pts: Vec<String> = e
            .points
            .iter()
            .map(|(x, y)| format!("{x:.1},{y:.1}"))
            .collect();
        let _ = writeln!(
            out,
            "<polyline points=\"{}\"><title>{}</title></polyline>",
            pts.join(" "),
            xml_escape(&e.label)
        );
    }
    for &i in &layout.loops {
        let n = &layout.nodes[i];
        let (x, y) = (n.x + n.width / 2.0, n.y);
        let _ = writeln!(
            out,
            "<path d=\"M {:.1} {:.1} C {:.1} {:.1}, {:.1} {:.1}, {:.1} {:.1}\"/>",
            x,
            y - 5.0,
            x + 22.0,
            y - 18.0,
            x + 22.0,
            y + 18.0,
            x,
            y + 5.0
        );
    }
    out.push_str("</g>\n<g font-size=\"8\" fill=\"#335\" text-anchor=\"middle\">\n");
    for e in &layout.edges {
        let (x0, y0) = e.points[0];
        let (x1, y1) = e.points[e.points.len() - 1];
        let _ = writeln!(
            out,
            "<text x=\"{:.1}\" y=\"{:.1}\">{}</text>",
            (x0 + x1) / 2.0,
            (y0 + y1) / 2.0,
            xml_escape(&e.label)
        );
    }
    out.push_str("</g>\n<g font-size=\"10\" text-anchor=\"middle\">\n");
    for n in &layout.nodes {
        let (hw, hh) = (n.width / 2.0, n.height / 2.0);
        if n.waypoint {
            let d = 12.0;
            let _ = writeln!(
                out,
                "<polygon points=\"{:.1},{:.1} {:.1},{:.1} {:.1},{:.1} {:.1},{:.1} {:.1},{:.1} {:.1},{:.1}\" fill=\"#fff6dc\" stroke=\"#a70\"/>",
                n.x - hw, n.y,
                n.x - hw + d, n.y - hh,
                n.x + hw - d, n.y - hh,
                n.x + hw, n.y,
                n.x + hw - d, n.y + hh,
                n.x - hw + d, n.y + hh,
            );
        } else {
            let _ = writeln!(
                out,
                "<ellipse cx=\"{:.1}\" cy=\"{:.1}\" rx=\"{:.1}\" ry=\"{:.1}\" fill=\"#e8f0ff\" stroke=\"#236\"/>",
                n.x, n.y, hw, hh
            );
        }
        let top = n.y - (n.lines.len() as f64 - 1.0) * 13.0 / 2.0 + 3.5;
        for (k, line) in n.lines.iter().enumerate() {
            let _ = writeln!(
                out,
                "<text x=\"{:.1}\" y=\"{:.1}\">{}</text>",
                n.x,
                top + k as f64 * 13.0,
                xml_escape(line)
            );
        }
    }
    out.push_str("</g>\n</svg>\n");
    out
}
