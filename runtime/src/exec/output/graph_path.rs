//! [`graph_path_svg`]: the compiled graph on its own layered layout
//! ([`crate::graph::layout`]) with the executed path drawn over it: grasp states as
//! ellipses, waypoint states as hexagons, visited states filled, every step of the
//! executed sequence of states a numbered red arrow. The drawing scales to the page width
//! (`width="100%"` and a `viewBox`); every node is a `<g data-state="name">` with the
//! state's full name as its title, so the page can mark the state at the time cursor.
//! [`short_state_label`] shortens the labels so the layout stays legible when scaled.

use std::fmt::Write;

use super::svg_plot::xml_escape;
use crate::artifact::StateDef;
use crate::graph::layout::Layout;

/// A short label of a state for the drawing (the table under it names them in full): a
/// waypoint state by its index; a grasp state by its index and one `gripper→handle` line
/// per grasp (names without their body prefix).
pub fn short_state_label(index: usize, state: &StateDef) -> String {
    if state.waypoint.is_some() {
        return index.to_string();
    }
    let last = |s: &str| s.rsplit('/').next().unwrap_or(s).to_string();
    let lines: Vec<String> = state
        .name
        .split(" : ")
        .map(|part| match part.split_once(" grasps ") {
            Some((g, h)) => format!("{}\u{2192}{}", last(g), last(h)),
            None => part.to_string(),
        })
        .collect();
    format!("{index} | {}", lines.join(" | "))
}

/// The table of the drawing's states: index, kind, full name, the steps of the executed
/// path that reach it.
pub fn state_table(names: &[String], waypoints: &[bool], visited: &[String]) -> String {
    let mut o = String::from(
        "<table class=\"states\"><tr><th>#</th><th>state</th><th>reached at step</th></tr>",
    );
    for (i, name) in names.iter().enumerate() {
        let steps: Vec<String> = visited
            .iter()
            .enumerate()
            .filter(|(_, v)| *v == name)
            .map(|(k, _)| k.to_string())
            .collect();
        let _ = write!(
            o,
            "<tr{}><td>{i}</td><td><code>{}</code>{}</td><td>{}</td></tr>",
            if steps.is_empty() {
                ""
            } else {
                " class=\"visited\""
            },
            xml_escape(name),
            if waypoints.get(i).copied().unwrap_or(false) {
                " (waypoint)"
            } else {
                ""
            },
            steps.join(", ")
        );
    }
    o.push_str("</table>");
    o
}

/// The drawing (an `<svg>` element); `names[i]` is the full name of layout state `i`.
pub fn graph_path_svg(layout: &Layout, names: &[String], visited: &[String]) -> String {
    let (w, h) = (layout.width.max(200.0), layout.height + 10.0);
    let mut o = String::new();
    let _ = write!(
        o,
        r##"<svg xmlns="http://www.w3.org/2000/svg" class="graph" width="100%" viewBox="0 0 {w:.1} {h:.1}" font-family="sans-serif" font-size="11"><defs><marker id="path-arrow" viewBox="0 0 10 10" refX="9" refY="5" markerWidth="6" markerHeight="6" orient="auto-start-reverse"><path d="M 0 0 L 10 5 L 0 10 z" fill="#d62728"/></marker><marker id="edge-arrow" viewBox="0 0 10 10" refX="9" refY="5" markerWidth="5" markerHeight="5" orient="auto-start-reverse"><path d="M 0 0 L 10 5 L 0 10 z" fill="#999"/></marker></defs>"##
    );
    let node_of = |name: &str| {
        names
            .iter()
            .position(|n| n == name)
            .and_then(|i| layout.nodes.iter().position(|n| n.state == i))
    };
    // The compiled edges (both directions of a pair: arrowheads at both ends).
    o.push_str(r##"<g stroke="#aaa" stroke-width="1" fill="none">"##);
    for e in &layout.edges {
        let (a, b) = (&layout.nodes[e.from], &layout.nodes[e.to]);
        let (p0, p1) = border_points(a, b);
        let _ = write!(
            o,
            r##"<line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" marker-start="url(#edge-arrow)" marker-end="url(#edge-arrow)"><title>{}</title></line>"##,
            p0.0,
            p0.1,
            p1.0,
            p1.1,
            xml_escape(&e.label)
        );
    }
    o.push_str("</g>");
    let visited_node: Vec<bool> = layout
        .nodes
        .iter()
        .map(|n| {
            names
                .get(n.state)
                .is_some_and(|name| visited.iter().any(|v| v == name))
        })
        .collect();
    for (k, n) in layout.nodes.iter().enumerate() {
        let name = names.get(n.state).map(String::as_str).unwrap_or("");
        let fill = match (visited_node[k], n.waypoint) {
            (true, _) => "#ffd8a8",
            (false, true) => "#fff6dc",
            (false, false) => "#e8f0ff",
        };
        let (hw, hh) = (n.width / 2.0, n.height / 2.0);
        let _ = write!(
            o,
            r##"<g class="state" data-state="{}"><title>{}</title>"##,
            xml_escape(name),
            xml_escape(name)
        );
        if n.waypoint {
            let d = 10.0;
            let _ = write!(
                o,
                r##"<polygon points="{:.1},{:.1} {:.1},{:.1} {:.1},{:.1} {:.1},{:.1} {:.1},{:.1} {:.1},{:.1}" fill="{fill}" stroke="#a70"/>"##,
                n.x - hw,
                n.y,
                n.x - hw + d,
                n.y - hh,
                n.x + hw - d,
                n.y - hh,
                n.x + hw,
                n.y,
                n.x + hw - d,
                n.y + hh,
                n.x - hw + d,
                n.y + hh,
            );
        } else {
            let _ = write!(
                o,
                r##"<ellipse cx="{:.1}" cy="{:.1}" rx="{hw:.1}" ry="{hh:.1}" fill="{fill}" stroke="#236"/>"##,
                n.x, n.y
            );
        }
        let top = n.y - (n.lines.len() as f64 - 1.0) * 13.0 / 2.0 + 3.5;
        for (i, line) in n.lines.iter().enumerate() {
            let _ = write!(
                o,
                r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">{}</text>"#,
                n.x,
                top + i as f64 * 13.0,
                xml_escape(line)
            );
        }
        o.push_str("</g>");
    }
    // The executed path, over the nodes.
    o.push_str(r##"<g fill="none" stroke="#d62728" stroke-width="2.2">"##);
    let mut labels = String::new();
    for (k, pair) in visited.windows(2).enumerate() {
        let (Some(a), Some(b)) = (node_of(&pair[0]), node_of(&pair[1])) else {
            continue;
        };
        let (na, nb) = (&layout.nodes[a], &layout.nodes[b]);
        let (p0, p1) = border_points(na, nb);
        let (dx, dy) = (p1.0 - p0.0, p1.1 - p0.1);
        let len = (dx * dx + dy * dy).sqrt().max(1e-9);
        // Bend to the left of the direction of travel, so a step back is drawn apart.
        let bend = 14.0 + 4.0 * (k % 3) as f64;
        let (mx, my) = (
            (p0.0 + p1.0) / 2.0 - dy / len * bend,
            (p0.1 + p1.1) / 2.0 + dx / len * bend,
        );
        let _ = write!(
            o,
            r#"<path d="M {:.1} {:.1} Q {mx:.1} {my:.1} {:.1} {:.1}" marker-end="url(#path-arrow)"><title>step {}: {} → {}</title></path>"#,
            p0.0,
            p0.1,
            p1.0,
            p1.1,
            k + 1,
            xml_escape(&pair[0]),
            xml_escape(&pair[1])
        );
        let _ = write!(
            labels,
            r##"<text x="{mx:.1}" y="{:.1}" fill="#d62728" font-weight="bold" stroke="#fff" stroke-width="3" paint-order="stroke" text-anchor="middle">{}</text>"##,
            my + 4.0,
            k + 1
        );
    }
    o.push_str("</g>");
    o.push_str(&labels);
    o.push_str("</svg>");
    o
}

/// Where the segment between the centres of `a` and `b` leaves `a` and enters `b` (their
/// bounding boxes), so arrowheads sit on the node borders.
fn border_points(
    a: &crate::graph::layout::NodeBox,
    b: &crate::graph::layout::NodeBox,
) -> ((f64, f64), (f64, f64)) {
    let (dx, dy) = (b.x - a.x, b.y - a.y);
    let exit = |n: &crate::graph::layout::NodeBox, sx: f64, sy: f64| {
        // The largest t with (t·dx, t·dy) inside the box, on the side given by the signs.
        let tx = if dx.abs() > 1e-9 {
            n.width / 2.0 / dx.abs()
        } else {
            f64::INFINITY
        };
        let ty = if dy.abs() > 1e-9 {
            n.height / 2.0 / dy.abs()
        } else {
            f64::INFINITY
        };
        let t = tx.min(ty).min(0.5);
        (n.x + sx * t * dx, n.y + sy * t * dy)
    };
    (exit(a, 1.0, 1.0), exit(b, -1.0, -1.0))
}
