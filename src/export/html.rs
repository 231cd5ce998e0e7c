//! `report/index.html`: one self-contained page per run set (no network: inline
//! CSS, SVG, data and a small hand-written script) that opens from `file://`.
//! Per task the metrics table with statuses, the figures, the best grasps and
//! the verdict; with a sweep the simulation table; and a 3D replay of every
//! run that has waypoints: the robot from the URDF's primitive visuals (those
//! of `/robot_geometry`) placed by forward kinematics in the page, a line
//! through the links drawn by meshes only, the table and the object; play, pause,
//! scrub, turn and zoom; the torques over time with the time cursor; the run's
//! MCAP recording and how to open it.

use std::fmt::Write as _;

use nalgebra::UnitQuaternion;
use serde_json::json;

use crate::model::{Chain, Geometry, JointKind, RobotTree};
use crate::pipeline::{Inputs, RunResult, TaskOutcome};
use crate::sim::SimSummary;

/// Frames per second of a replay at most (waypoints are decimated to it).
pub const REPLAY_FPS: f64 = 25.0;
/// Frames of one replay at most (longer runs are decimated further).
pub const MAX_FRAMES: usize = 600;
/// Runs whose replay a page embeds at most (the first ones in task-major
/// order; the page says how many it left out): with [`MAX_FRAMES`], a page of
/// at most about 12 MB.
pub const MAX_REPLAYS: usize = 100;

fn esc(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// Numbers rounded for the page (a replay needs 0.1 mm, not 17 digits).
fn r6(x: f64) -> f64 {
    (x * 1e6).round() / 1e6
}

/// `[x, y, z, qx, qy, qz, qw]`, rounded for the page.
fn pose7(x: &crate::spatial::Pose) -> Vec<f64> {
    let q = UnitQuaternion::from_rotation_matrix(&x.rotation);
    let c = x.translation.vector;
    vec![r6(c.x), r6(c.y), r6(c.z), r6(q.i), r6(q.j), r6(q.k), r6(q.w)]
}

/// The robot as the page draws it: every link of the URDF tree reached from the
/// chain's base link (the base at the identity, as on `/tf`), each placed from
/// the link it was reached from through one joint (`up`: walked from child to
/// parent, so the joint's transform is inverted), at the arm's joint value `qi`
/// or at 0 for joints off the arm; the links' primitive visuals (the
/// `/robot_geometry` boxes, cylinders and spheres); the links whose visuals
/// are all meshes (where the way from the base to the tip has one, the page
/// draws a line through the links on that way that have no primitive); that
/// way; the tip's slot.
fn robot_model(tree: &RobotTree, chain: &Chain) -> serde_json::Value {
    let names = chain.joint_names();
    let Some(base) = tree.link_id(&chain.base_link) else { return serde_json::Value::Null };
    let steps = tree.walk_from(base);
    let mut order = vec![base];
    let mut slot = vec![usize::MAX; tree.links.len()];
    slot[base] = 0;
    let mut from = vec![usize::MAX];
    let mut links = vec![json!({ "name": tree.links[base].name, "from": -1 })];
    for st in &steps {
        slot[st.to] = order.len();
        order.push(st.to);
        from.push(slot[st.from]);
        let jt = &tree.joints[st.joint];
        let kind = match jt.kind {
            JointKind::Revolute | JointKind::Continuous => "r",
            JointKind::Prismatic => "p",
            JointKind::Fixed | JointKind::Floating | JointKind::Planar => "f",
        };
        let qi = names.iter().position(|n| *n == jt.name).map_or(-1, |k| k as i64);
        let axis: Vec<f64> = jt.axis.iter().map(|v| r6(*v)).collect();
        links.push(json!({
            "name": tree.links[st.to].name, "from": slot[st.from], "o": pose7(&jt.origin), "ax": axis, "k": kind,
            "qi": qi, "up": st.up,
        }));
    }
    let grey = [0.69, 0.69, 0.72, 1.0];
    let mut shapes = Vec::new();
    let mut meshes_only = Vec::new();
    for (k, &l) in order.iter().enumerate() {
        let visuals = &tree.links[l].visuals;
        if !visuals.is_empty() && visuals.iter().all(|v| matches!(v.geometry, Geometry::Mesh { .. })) {
            meshes_only.push(k);
        }
        for v in visuals {
            let (kind, size) = match &v.geometry {
                Geometry::Box { size } => ("box", vec![size.x, size.y, size.z]),
                Geometry::Cylinder { radius, length } => ("cylinder", vec![*radius, *length]),
                Geometry::Sphere { radius } => ("sphere", vec![*radius]),
                Geometry::Mesh { .. } => continue,
            };
            let size: Vec<f64> = size.into_iter().map(r6).collect();
            let c = v.rgba.unwrap_or(grey);
            shapes.push(json!({ "l": k, "t": kind, "s": size, "p": pose7(&v.origin), "c": c }));
        }
    }
    let tip = tree.link_id(&chain.tip_frame).map(|t| slot[t]).filter(|&s| s != usize::MAX);
    let mut skeleton = Vec::new();
    if let Some(mut s) = tip {
        while s != usize::MAX && skeleton.len() <= order.len() {
            skeleton.push(s);
            s = from[s];
        }
        skeleton.reverse();
    }
    json!({ "links": links, "shapes": shapes, "meshes_only": meshes_only, "skeleton": skeleton, "tip": tip })
}

/// The object's shape for the page's drawing: a primitive (`t`, its
/// dimensions `s` as the URDF's shapes are given) or a mesh's vertices and
/// triangles, in the object frame.
fn object_shape(solid: &crate::model::Solid) -> serde_json::Value {
    use crate::model::Solid;
    match solid {
        Solid::Box { size } => json!({ "t": "box", "s": size.as_slice() }),
        Solid::Cylinder { radius, length } => json!({ "t": "cylinder", "s": [radius, length] }),
        Solid::Sphere { radius } => json!({ "t": "sphere", "s": [radius] }),
        Solid::Mesh(m) => json!({
            "t": "mesh",
            "s": [],
            "v": m.vertices.iter().map(|v| [v.x, v.y, v.z]).collect::<Vec<_>>(),
            "f": m.triangles,
        }),
    }
}

/// A run's replay: times, per frame the arm's joint positions and the object's
/// pose (base frame), and the analytic joint torques, at waypoints picked
/// evenly in time (at most [`REPLAY_FPS`] and [`MAX_FRAMES`]).
fn replay(r: &RunResult) -> Option<serde_json::Value> {
    let w = &r.waypoints;
    if w.len() < 2 {
        return None;
    }
    let span = w[w.len() - 1].t - w[0].t;
    let wanted = ((span * REPLAY_FPS).ceil() as usize + 1).clamp(2, MAX_FRAMES);
    let step = (w.len() as f64 / wanted as f64).max(1.0);
    let mut picks: Vec<usize> = (0..wanted).map(|k| ((k as f64 * step) as usize).min(w.len() - 1)).collect();
    picks.dedup();
    if picks.last() != Some(&(w.len() - 1)) {
        picks.push(w.len() - 1);
    }
    let (mut t, mut q, mut obj) = (vec![], vec![], vec![]);
    for &k in &picks {
        let x = &w[k];
        t.push(r6(x.t));
        q.push(x.q.iter().map(|v| r6(*v)).collect::<Vec<f64>>());
        obj.push(pose7(&x.base_from_object));
    }
    let tau: Vec<Vec<f64>> = picks.iter().map(|&k| w[k].tau.iter().map(|v| r6(*v)).collect()).collect();
    Some(json!({ "t": t, "q": q, "object": obj, "tau": tau }))
}

/// The figures of `task` (title, svg) inline, in one wrapping row.
fn figure_row(body: &mut String, figures: &[(String, Vec<(String, String)>)], task: &str) {
    if let Some((_, figs)) = figures.iter().find(|(t, _)| t == task) {
        body.push_str("<div class=figs>");
        for (title, svg) in figs {
            let _ = write!(body, "<figure><div class=svg>{svg}</div><figcaption>{}</figcaption></figure>", esc(title));
        }
        body.push_str("</div>");
    }
}

fn status_class(label: &str) -> &'static str {
    match label {
        "ok" => "ok",
        "interrupted" => "warn",
        _ => "bad",
    }
}

/// The page. `figures`: per task the SVG texts to show (title, svg);
/// `recordings`: the MCAP file of a (task, grasp number), relative to the
/// output directory, where one was written.
#[must_use]
pub fn index(
    inputs: &Inputs,
    outcomes: &[TaskOutcome],
    figures: &[(String, Vec<(String, String)>)],
    sims: Option<&[SimSummary]>,
    recordings: &[(String, usize, String)],
) -> String {
    let s = &inputs.setup.scene;
    let o = &s.object;
    let joints = inputs.setup.chain.joint_names();
    let mut runs = Vec::new();
    let mut skipped = 0;
    let mut body = String::new();
    let _ = write!(
        body,
        "<h1>postgrasp: {}</h1><p class=meta>{} &middot; {} &middot; {} grasps ({}) &middot; {} task(s) &middot; postgrasp {}</p>",
        esc(&s.description),
        esc(&s.source),
        esc(&inputs.setup.tree.name),
        inputs.grasps.len(),
        esc(&inputs.grasp_set),
        outcomes.len(),
        env!("CARGO_PKG_VERSION")
    );
    for out in outcomes {
        let task = out.task;
        let _ = write!(
            body,
            "<section id=\"task-{}\"><h2>{} <small>{}</small></h2><p class=verdict>{}</p>",
            esc(&task.name),
            esc(&task.name),
            esc(&task.description),
            esc(&out.selection.verdict)
        );
        body.push_str("<table><tr><th>grasp</th><th>label</th><th>H_TOV</th><th>H_TME</th><th>H_TEM</th><th>margin</th><th>τ/limit</th><th>status</th><th></th></tr>");
        for (r, mark) in out.runs.iter().zip(&out.marks) {
            let best = |b: Option<usize>| if b == Some(r.grasp) { " best" } else { "" };
            let m = r.metrics.as_ref();
            let f = |v: Option<f64>, d: usize| v.map_or_else(|| "–".to_string(), |x| format!("{x:.d$}"));
            let peak = m.map(|m| m.peak_torque_fraction.iter().copied().fold(0.0, f64::max));
            let label = r.status.label();
            let run_id = runs.len();
            let data = if runs.len() < MAX_REPLAYS {
                replay(r)
            } else {
                skipped += usize::from(r.waypoints.len() >= 2);
                None
            };
            let has_replay = match data {
                Some(v) => {
                    let recording =
                        recordings.iter().find(|(t, g, _)| *t == task.name && *g == r.grasp).map(|(_, _, f)| f);
                    runs.push(json!({
                        "task": task.name, "grasp": r.grasp, "label": r.label, "status": label,
                        "reason": r.status.describe(), "recording": recording, "data": v,
                    }));
                    true
                }
                None => false,
            };
            let _ = write!(
                body,
                "<tr data-run=\"{}\"><td>{}</td><td>{}</td><td class=\"num{}\">{}</td><td class=\"num{}\">{}</td><td class=\"num{}\">{}</td><td class=num>{}</td><td class=num>{}</td><td class=\"{}\" title=\"{}\">{}</td><td>{}</td></tr>",
                if has_replay { run_id.to_string() } else { String::new() },
                r.grasp,
                esc(&r.label),
                best(out.selection.best_tov),
                f(m.map(|m| m.h_tov), 6),
                best(out.selection.best_tme),
                f(m.map(|m| m.h_tme), 2),
                best(out.selection.best_tem),
                f(m.map(|m| m.h_tem), 5),
                f(m.map(|m| m.min_limit_margin), 3),
                f(peak, 3),
                if mark.is_some() { "warn" } else { status_class(label) },
                esc(&mark.as_ref().map_or_else(|| r.status.describe(), |m| format!("{label}, {}", m.describe()))),
                esc(&mark.as_ref().map_or_else(|| r.status.describe(), |m| format!("{label}, {}", m.label()))),
                if has_replay { format!("<button onclick=\"pick({run_id})\">replay</button>") } else { String::new() }
            );
        }
        body.push_str("</table>");
        figure_row(&mut body, figures, &task.name);
        body.push_str("</section>");
    }
    if let Some(sims) = sims {
        body.push_str("<section id=simulation><h2>Simulation <small>rapier3d-f64, computed torque</small></h2><table><tr><th>task</th><th>grasp</th><th>tracking (rad)</th><th>object path (m)</th><th>placed (m)</th><th>max rel RMS Δτ</th><th>saturated steps</th><th>slip (mm)</th><th>status</th></tr>");
        for m in sims {
            let rel = m.rel_rms_tau_diff.iter().copied().fold(0.0, f64::max);
            let label = m.status.label();
            if !m.ran() {
                let _ = write!(
                    body,
                    "<tr><td>{}</td><td>{}</td><td class=num colspan=6>not simulated</td><td class=\"{}\">{}</td></tr>",
                    esc(&m.task),
                    m.grasp,
                    status_class(label),
                    esc(&crate::export::markdown::sim_status_line(m))
                );
                continue;
            }
            let _ = write!(
                body,
                "<tr><td>{}</td><td>{}</td><td class=num>{:.2e}</td><td class=num>{:.2e}</td><td class=num>{:.2e}</td><td class=num>{:.2e}</td><td class=num>{}</td><td class=num>{}</td><td class=\"{}\">{}</td></tr>",
                esc(&m.task),
                m.grasp,
                m.max_tracking_error,
                m.max_object_error,
                m.final_object_error,
                rel,
                m.saturation_steps,
                m.max_slip_mm.map_or_else(|| "–".into(), |x| format!("{x:.2}")),
                status_class(label),
                esc(&crate::export::markdown::sim_status_line(m))
            );
        }
        body.push_str("</table></section>");
    }
    let scene = json!({
        "table": { "size": s.table.size.as_slice(), "position": s.table.position.as_slice() },
        "object": object_shape(&o.solid),
        "joints": joints,
        "robot": robot_model(&inputs.setup.tree, &inputs.setup.chain),
        "layout": crate::record::layout_file(&inputs.setup.tree, &inputs.setup.chain, s.arm.as_deref()),
    });
    let more = if skipped > 0 {
        format!("<p class=meta>the replays of the first {MAX_REPLAYS} runs are on this page; the {skipped} others are in the waypoint files</p>")
    } else {
        String::new()
    };
    let data = json!({ "scene": scene, "runs": runs });
    let data = serde_json::to_string(&data).unwrap_or_else(|_| "{}".into()).replace("</", "<\\/");
    format!(
        "<!DOCTYPE html><html lang=en><head><meta charset=utf-8><title>postgrasp report</title><style>{CSS}</style></head><body>{body}\
<section id=replay><h2>Replay <small id=rtitle>pick a run</small></h2>{more}<div class=player><canvas id=view width=640 height=480></canvas>\
<div><canvas id=torque width=560 height=300></canvas><div class=controls><button id=play>play</button> <input id=scrub type=range min=0 max=1000 value=0> <span id=clock>0.00 s</span></div>\
<p class=hint>drag to turn the view, wheel to zoom; the analytic run (the waypoints), torques from RNEA</p><p id=rec class=hint></p></div></div></section>\
<script id=data type=application/json>{data}</script><script>{JS}</script></body></html>\n"
    )
}

const CSS: &str = "body{font:14px system-ui,sans-serif;margin:24px;color:#222;max-width:1300px}h1{font-size:22px}h2{font-size:18px;margin-top:32px}small{color:#666;font-weight:normal}\
table{border-collapse:collapse;margin:8px 0}td,th{padding:3px 8px;border-bottom:1px solid #ddd;text-align:left}td.num{text-align:right;font-variant-numeric:tabular-nums}\
td.best{font-weight:bold;background:#eef6ff}td.ok{color:#176b2c}td.bad{color:#b00020}td.warn{color:#a06000}.meta{color:#555}.verdict{font-style:italic}\
.figs{display:flex;flex-wrap:wrap;gap:12px}figure{margin:0;max-width:620px}.svg svg{width:100%;height:auto}figcaption{color:#555;font-size:12px}\
.player{display:flex;gap:16px;flex-wrap:wrap}canvas{border:1px solid #ccc;background:#fafafa}.controls{margin-top:8px}#scrub{width:380px}.hint{color:#777;font-size:12px}tr.sel{outline:2px solid #4a90d9}";

const JS: &str = r#"
const D = JSON.parse(document.getElementById('data').textContent);
const view = document.getElementById('view'), g = view.getContext('2d');
const tq = document.getElementById('torque'), h = tq.getContext('2d');
const RB = D.scene.robot || {links: [], shapes: [], skeleton: []};
let run = null, frame = 0, playing = false, yaw = -0.9, pitch = 0.45, last = 0, tnow = 0, C = [0, 0, 0], S = 300, zoom = 1;
const I3 = [1, 0, 0, 0, 1, 0, 0, 0, 1];
function qm(q) { const [x, y, z, w] = q; return [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w), 2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w), 2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]; }
function mm(a, b) { const r = new Array(9); for (let i = 0; i < 3; i++) for (let j = 0; j < 3; j++) r[3 * i + j] = a[3 * i] * b[j] + a[3 * i + 1] * b[3 + j] + a[3 * i + 2] * b[6 + j]; return r; }
function mv(a, v) { return [a[0] * v[0] + a[1] * v[1] + a[2] * v[2], a[3] * v[0] + a[4] * v[1] + a[5] * v[2], a[6] * v[0] + a[7] * v[1] + a[8] * v[2]]; }
function comp(A, B) { const p = mv(A.R, B.p); return {R: mm(A.R, B.R), p: [A.p[0] + p[0], A.p[1] + p[1], A.p[2] + p[2]]}; }
function inv(A) { const T = [A.R[0], A.R[3], A.R[6], A.R[1], A.R[4], A.R[7], A.R[2], A.R[5], A.R[8]], p = mv(T, A.p); return {R: T, p: [-p[0], -p[1], -p[2]]}; }
function pose(a) { return {R: qm(a.slice(3, 7)), p: a.slice(0, 3)}; }
function axang(u, t) { const [x, y, z] = u, c = Math.cos(t), s = Math.sin(t), k = 1 - c; return [c + x * x * k, x * y * k - z * s, x * z * k + y * s, y * x * k + z * s, c + y * y * k, y * z * k - x * s, z * x * k - y * s, z * y * k + x * s, c + z * z * k]; }
RB.links.forEach(L => { if (L.o) L.O = pose(L.o); });
RB.shapes.forEach(s => s.P = pose(s.p));
const meshOnly = new Set(RB.meshes_only || []), primitive = new Set(RB.shapes.map(s => s.l));
const stickFigure = RB.skeleton.some(b => meshOnly.has(b));
// Every link's pose in the base frame at the arm's joint positions q.
function linkPoses(q) {
  const P = [];
  RB.links.forEach(L => {
    if (L.from < 0) { P.push({R: I3, p: [0, 0, 0]}); return; }
    const v = L.qi >= 0 ? q[L.qi] : 0, M = {R: L.k === 'r' ? axang(L.ax, v) : I3, p: L.k === 'p' ? L.ax.map(a => a * v) : [0, 0, 0]};
    const X = comp(L.O, M); P.push(comp(P[L.from], L.up ? inv(X) : X));
  });
  return P;
}
function rot(p) { const cy = Math.cos(yaw), sy = Math.sin(yaw), cp = Math.cos(pitch), sp = Math.sin(pitch);
  const x = p[0] * cy - p[1] * sy, y = p[0] * sy + p[1] * cy; return [x, y * cp - p[2] * sp, y * sp + p[2] * cp]; }
function proj(p) { const r = rot([p[0] - C[0], p[1] - C[1], p[2] - C[2]]), s = S * zoom; return [view.width / 2 + r[0] * s, view.height / 2 - r[2] * s, r[1]]; }
// Faces of a shape placed at X: a box's six, a cylinder's 16 sides and two caps; a sphere is one disc.
function faces(t, size, X) {
  const at = v => { const r = mv(X.R, v); return [X.p[0] + r[0], X.p[1] + r[1], X.p[2] + r[2]]; };
  if (t === 'box') { const hx = size[0] / 2, hy = size[1] / 2, hz = size[2] / 2, P = [];
    for (let k = 0; k < 8; k++) P.push(at([(k & 1 ? 1 : -1) * hx, (k & 2 ? 1 : -1) * hy, (k & 4 ? 1 : -1) * hz]));
    return [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]].map(f => f.map(i => P[i])); }
  if (t === 'cylinder') { const [r, l] = size, n = 16, top = [], bot = [], F = [];
    for (let k = 0; k < n; k++) { const a = 2 * Math.PI * k / n; top.push(at([r * Math.cos(a), r * Math.sin(a), l / 2])); bot.push(at([r * Math.cos(a), r * Math.sin(a), -l / 2])); }
    for (let k = 0; k < n; k++) F.push([bot[k], bot[(k + 1) % n], top[(k + 1) % n], top[k]]);
    F.push(top); F.push(bot.slice().reverse()); return F; }
  // A mesh: its triangles, each with its outward normal (the centre of a concave solid says nothing).
  if (t === 'mesh') return size.f.map(tr => { const P = tr.map(i => at(size.v[i])), u = P[1].map((x, i) => x - P[0][i]), w = P[2].map((x, i) => x - P[0][i]);
    P.n = [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]]; return P; });
  return [];
}
function shade(c, f) { return `rgba(${Math.round(255 * c[0] * f)},${Math.round(255 * c[1] * f)},${Math.round(255 * c[2] * f)},${c[3]})`; }
// Collect the visible faces of a shape (outward normal towards the viewer) and spheres as discs.
function collect(list, t, size, X, colour) {
  if (t === 'sphere') { const s = proj(X.p); list.push({d: s[2], disc: [s[0], s[1], size[0] * S * zoom], fill: shade(colour, 0.9)}); return; }
  faces(t, size, X).forEach(f => {
    const m = f.reduce((a, p) => [a[0] + p[0] / f.length, a[1] + p[1] / f.length, a[2] + p[2] / f.length], [0, 0, 0]);
    const n = rot(f.n || [m[0] - X.p[0], m[1] - X.p[1], m[2] - X.p[2]]), len = Math.hypot(...n) || 1;
    if (n[1] / len > 1e-6) return;
    const pts = f.map(proj);
    list.push({d: pts.reduce((a, p) => a + p[2], 0) / pts.length, pts, fill: shade(colour, 0.55 + 0.45 * (-n[1] / len))});
  });
}
function frameAt(k) { const d = run.data; return {P: linkPoses(d.q[k]), o: d.object[k]}; }
// Centre and scale so that the robot, the table and the object fit the view at the first frame.
function fit() {
  const f = frameAt(0), T = D.scene.table, pts = f.P.map(X => X.p);
  for (let k = 0; k < 8; k++) pts.push([0, 1, 2].map(i => T.position[i] + ((k >> i) & 1 ? 0.5 : -0.5) * T.size[i]));
  pts.push(f.o.slice(0, 3));
  const lo = [0, 1, 2].map(i => Math.min(...pts.map(p => p[i]))), hi = [0, 1, 2].map(i => Math.max(...pts.map(p => p[i])));
  C = [0, 1, 2].map(i => (lo[i] + hi[i]) / 2); S = 0.8 * Math.min(view.width, view.height) / Math.max(1e-3, Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]));
}
function draw() {
  g.clearRect(0, 0, view.width, view.height); if (!run) return;
  const d = run.data, k = Math.min(frame, d.t.length - 1), f = frameAt(k), T = D.scene.table, list = [];
  collect(list, 'box', T.size, {R: I3, p: T.position}, [0.75, 0.63, 0.47, 0.9]);
  // The object stands on the table: never behind its top, whatever the faces' mean depths say.
  const table = Math.min(...list.map(e => e.d)), O = D.scene.object, at = list.length;
  collect(list, O.t, O.t === 'mesh' ? O : O.s, pose(f.o), [0.27, 0.51, 0.78, 0.95]);
  const far = Math.max(...list.slice(at).map(e => e.d)), shift = Math.max(0, far - table + 1e-9);
  for (let i = at; i < list.length; i++) list[i].d -= shift;
  RB.shapes.forEach(s => collect(list, s.t, s.s, comp(f.P[s.l], s.P), s.c));
  list.sort((a, b) => b.d - a.d).forEach(e => {
    g.beginPath(); if (e.disc) g.arc(e.disc[0], e.disc[1], e.disc[2], 0, 2 * Math.PI);
    else e.pts.forEach((p, i) => i ? g.lineTo(p[0], p[1]) : g.moveTo(p[0], p[1]));
    g.closePath(); g.fillStyle = e.fill; g.fill(); g.lineWidth = 0.5; g.strokeStyle = 'rgba(0,0,0,0.35)'; g.stroke();
  });
  // A robot drawn by meshes (not loaded here): a line through the links without a primitive on the way to the tip.
  g.strokeStyle = '#c0392b'; g.lineWidth = 4; g.lineCap = 'round';
  for (let i = 1; i < RB.skeleton.length; i++) { const b = RB.skeleton[i]; if (!stickFigure || primitive.has(b)) continue;
    const A = proj(f.P[RB.skeleton[i - 1]].p), B = proj(f.P[b].p); g.beginPath(); g.moveTo(A[0], A[1]); g.lineTo(B[0], B[1]); g.stroke(); }
  tnow = d.t[k]; document.getElementById('clock').textContent = tnow.toFixed(2) + ' s'; drawTorque();
}
function drawTorque(){h.clearRect(0,0,tq.width,tq.height);if(!run)return;const d=run.data,n=d.tau[0].length;
 let lo=Infinity,hi=-Infinity;d.tau.forEach(r=>r.forEach(v=>{lo=Math.min(lo,v);hi=Math.max(hi,v);}));if(hi-lo<1e-9){hi=lo+1;}
 const t0=d.t[0],t1=d.t[d.t.length-1],X=t=>40+(t-t0)/(t1-t0)*(tq.width-50),Y=v=>tq.height-20-(v-lo)/(hi-lo)*(tq.height-30);
 const colours=['#1f77b4','#ff7f0e','#2ca02c','#d62728','#9467bd','#8c564b','#e377c2','#7f7f7f'];
 for(let j=0;j<n;j++){h.strokeStyle=colours[j%8];h.lineWidth=1.5;h.beginPath();d.tau.forEach((r,i)=>{i?h.lineTo(X(d.t[i]),Y(r[j])):h.moveTo(X(d.t[i]),Y(r[j]));});h.stroke();
  h.fillStyle=colours[j%8];h.fillText(D.scene.joints[j]||('j'+j),X(t0)+4+70*j%490,12+12*Math.floor(70*j/490));}
 h.strokeStyle='#000';h.beginPath();h.moveTo(X(tnow),10);h.lineTo(X(tnow),tq.height-20);h.stroke();
 h.fillStyle='#444';h.fillText(hi.toFixed(1)+' N·m',2,20);h.fillText(lo.toFixed(1),2,tq.height-22);h.fillText('τ over the task (s)',tq.width/2-40,tq.height-4);}
function show(i) {
  run = D.runs[i]; frame = 0; fit();
  document.getElementById('rtitle').textContent = run.task + ', grasp ' + run.grasp + ' (' + run.label + '): ' + run.reason;
  const rec = document.getElementById('rec');
  rec.textContent = run.recording ? 'recording: ' + run.recording + ' (beside report/); to watch it in Foxglove: foxglove-studio ' + run.recording +
    ' (or Open local file), then import the layout ' + D.scene.layout : 'no recording of this run (only sweep and simulate write them)';
  document.querySelectorAll('tr.sel').forEach(r => r.classList.remove('sel')); const row = document.querySelector('tr[data-run="' + i + '"]'); if (row) row.classList.add('sel');
  document.getElementById('scrub').value = 0; draw();
}
function pick(i){show(i);document.getElementById('replay').scrollIntoView();}
document.getElementById('scrub').oninput=e=>{if(!run)return;frame=Math.round(e.target.value/1000*(run.data.t.length-1));draw();};
document.getElementById('play').onclick=()=>{playing=!playing;document.getElementById('play').textContent=playing?'pause':'play';last=performance.now();if(playing)requestAnimationFrame(tick);};
function tick(now){if(!playing||!run)return;const d=run.data;const dt=(now-last)/1000;last=now;tnow+=dt;if(tnow>d.t[d.t.length-1])tnow=d.t[0];
 let k=0;while(k<d.t.length-1&&d.t[k+1]<=tnow)k++;frame=k;document.getElementById('scrub').value=Math.round(1000*k/(d.t.length-1));draw();tnow=Math.max(tnow,d.t[k]);requestAnimationFrame(tick);}
let drag=null;view.onmousedown=e=>drag=[e.clientX,e.clientY];window.onmouseup=()=>drag=null;
window.onmousemove=e=>{if(!drag)return;yaw+=(e.clientX-drag[0])*0.01;pitch=Math.max(-1.5,Math.min(1.5,pitch+(e.clientY-drag[1])*0.01));drag=[e.clientX,e.clientY];draw();};
view.onwheel=e=>{e.preventDefault();zoom=Math.max(0.2,Math.min(8,zoom*Math.exp(-e.deltaY*0.001)));draw();};
if(D.runs.length)show(0);else draw();
"#;

/// Candidates a `pareto` page embeds at most: every front member and feasible
/// candidate first, then rejected ones evenly spaced, up to this many (the page
/// says how many it left out).
pub const MAX_PARETO_POINTS: usize = 5000;

/// `report/index.html` of `pareto`: the objectives' scatter (two of them
/// chosen from menus; hover shows a candidate, a click selects it in the table
/// and draws it on the object), the front, the weighted-sum choice and the
/// knee, and the candidates' table. `report` is `pareto_<task>.json` as JSON.
#[must_use]
pub fn pareto_page(report: &serde_json::Value, object: &crate::model::Solid, title: &str) -> String {
    let all = report["candidates"].as_array().cloned().unwrap_or_default();
    let front: Vec<u64> = report["front"]
        .as_array()
        .map(|f| f.iter().filter_map(serde_json::Value::as_u64).collect())
        .unwrap_or_default();
    let feasible: Vec<&serde_json::Value> = all.iter().filter(|c| c["feasible"].as_bool() == Some(true)).collect();
    let rejected: Vec<&serde_json::Value> = all.iter().filter(|c| c["feasible"].as_bool() != Some(true)).collect();
    let room = MAX_PARETO_POINTS.saturating_sub(feasible.len().min(MAX_PARETO_POINTS));
    let mut kept: Vec<&serde_json::Value> = feasible.iter().take(MAX_PARETO_POINTS).copied().collect();
    if !rejected.is_empty() && room > 0 {
        let step = (rejected.len() as f64 / room as f64).max(1.0);
        let mut k = 0.0;
        while (k as usize) < rejected.len() && kept.len() < MAX_PARETO_POINTS {
            kept.push(rejected[k as usize]);
            k += step;
        }
    }
    let left_out = all.len() - kept.len();
    let points: Vec<serde_json::Value> = kept
        .iter()
        .map(|c| {
            json!({
                "grasp": c["grasp"], "label": c["label"], "feasible": c["feasible"], "status": c["status"],
                "reason": c["reason"], "h_tov": c["h_tov"], "h_tme": c["h_tme"], "h_tem": c["h_tem"],
                "grip_margin": c["grip_margin"], "rank": c["rank"], "position": c["position_in_object"],
                "approach": c["approach_in_object"], "closing": c["closing_axis_in_object"],
            })
        })
        .collect();
    let data = json!({
        "task": report["task"], "objectives": report["objectives"], "front": front,
        "weighted": report["weighted_sum_choice"], "knee": report["knee"], "points": points, "object": outline(object),
    });
    let data = serde_json::to_string(&data).unwrap_or_else(|_| "{}".into()).replace("</", "<\\/");
    let note = if left_out > 0 {
        format!(" ({left_out} rejected candidates left out of the page; all are in the JSON and CSV)")
    } else {
        String::new()
    };
    format!(
        "<!DOCTYPE html><html lang=en><head><meta charset=utf-8><title>postgrasp pareto</title><style>{CSS}\
#plot{{border:1px solid #ccc;background:#fff}}#tip{{position:fixed;pointer-events:none;background:#333;color:#fff;padding:4px 6px;font-size:12px;border-radius:3px;display:none}}\
#list{{max-height:420px;overflow:auto;display:block}}</style></head><body>\
<h1>{}</h1><p class=meta>{} candidates, {} feasible, {} on the Pareto front{}</p>\
<p>x <select id=xo></select> y <select id=yo></select> <span class=hint>grey: rejected; blue: feasible; red: the front; ◆ weighted-sum choice, ★ knee</span></p>\
<div class=player><svg id=plot width=640 height=460></svg><div><canvas id=grasp width=420 height=320></canvas><p id=picked class=meta>click a candidate</p></div></div>\
<h2>Candidates</h2><table id=list></table><div id=tip></div>\
<script id=data type=application/json>{data}</script><script>{PARETO_JS}</script></body></html>\n",
        esc(title),
        all.len(),
        feasible.len(),
        front.len(),
        esc(&note)
    )
}

const PARETO_JS: &str = r#"
const D = JSON.parse(document.getElementById('data').textContent);
const names = {tov:'H_TOV', tme:'H_TME', tem:'H_TEM', grip:'grip margin'}, keys = {tov:'h_tov', tme:'h_tme', tem:'h_tem', grip:'grip_margin'};
const objs = D.objectives.filter(o => keys[o]);
const xo = document.getElementById('xo'), yo = document.getElementById('yo');
objs.forEach((o, i) => { xo.add(new Option(names[o], o, false, i === 1)); yo.add(new Option(names[o], o, false, i === 0)); });
const svg = document.getElementById('plot'), tip = document.getElementById('tip'), NS = 'http://www.w3.org/2000/svg';
const front = new Set(D.front); let sel = null;
function el(n, a) { const e = document.createElementNS(NS, n); for (const k in a) e.setAttribute(k, a[k]); return e; }
function plot() {
  while (svg.firstChild) svg.removeChild(svg.firstChild);
  const kx = keys[xo.value], ky = keys[yo.value], pts = D.points.filter(p => Number.isFinite(p[kx]) && Number.isFinite(p[ky]));
  if (!pts.length) return;
  const lo = k => Math.min(...pts.map(p => p[k])), hi = k => Math.max(...pts.map(p => p[k]));
  const [x0, x1, y0, y1] = [lo(kx), hi(kx), lo(ky), hi(ky)], W = 640, H = 460, m = 50;
  const X = v => m + (v - x0) / ((x1 - x0) || 1) * (W - 2 * m), Y = v => H - m - (v - y0) / ((y1 - y0) || 1) * (H - 2 * m);
  svg.appendChild(el('line', {x1: m, y1: H - m, x2: W - m, y2: H - m, stroke: '#999'}));
  svg.appendChild(el('line', {x1: m, y1: m, x2: m, y2: H - m, stroke: '#999'}));
  const lab = (t, x, y, r) => { const e = el('text', {x, y, 'font-size': 12, fill: '#444', transform: r ? `rotate(-90 ${x} ${y})` : ''}); e.textContent = t; svg.appendChild(e); };
  lab(names[xo.value], W / 2 - 20, H - 12); lab(names[yo.value], 14, H / 2, true);
  lab(x0.toPrecision(4), m, H - m + 14); lab(x1.toPrecision(4), W - m - 30, H - m + 14); lab(y0.toPrecision(4), 2, H - m); lab(y1.toPrecision(4), 2, m + 4);
  pts.forEach(p => {
    const f = front.has(p.grasp), c = el(p.grasp === D.knee ? 'polygon' : 'circle', {});
    const cx = X(p[kx]), cy = Y(p[ky]);
    if (p.grasp === D.knee) c.setAttribute('points', [0,1,2,3,4,5,6,7,8,9].map(i => { const r = i % 2 ? 4 : 9, a = Math.PI / 5 * i - Math.PI / 2; return (cx + r * Math.cos(a)) + ',' + (cy + r * Math.sin(a)); }).join(' '));
    else { c.setAttribute('cx', cx); c.setAttribute('cy', cy); c.setAttribute('r', p.grasp === D.weighted ? 7 : f ? 5 : 3); }
    c.setAttribute('fill', !p.feasible ? '#bbb' : f ? '#d62728' : '#1f77b4');
    if (p.grasp === D.weighted) { c.setAttribute('stroke', '#000'); c.setAttribute('stroke-width', 2); }
    if (sel === p.grasp) { c.setAttribute('stroke', '#f0a000'); c.setAttribute('stroke-width', 3); }
    c.onmousemove = e => { tip.style.display = 'block'; tip.style.left = e.clientX + 12 + 'px'; tip.style.top = e.clientY + 12 + 'px';
      tip.textContent = `${p.grasp} ${p.label}: ${p.status}; ${names[xo.value]} ${p[kx].toPrecision(5)}, ${names[yo.value]} ${p[ky].toPrecision(5)}`; };
    c.onmouseleave = () => tip.style.display = 'none';
    c.onclick = () => pick(p.grasp);
    svg.appendChild(c);
  });
}
function table() {
  const t = document.getElementById('list');
  t.innerHTML = '<tr><th>grasp</th><th>label</th><th>status</th><th>rank</th>' + objs.map(o => '<th>' + names[o] + '</th>').join('') + '</tr>' +
    D.points.map(p => `<tr id="c${p.grasp}" onclick="pick(${p.grasp})"><td>${p.grasp}</td><td>${p.label}</td><td class="${p.feasible ? 'ok' : 'bad'}" title="${p.reason || ''}">${p.status}</td><td>${p.rank ?? '–'}</td>` +
      objs.map(o => `<td class=num>${Number.isFinite(p[keys[o]]) ? p[keys[o]].toPrecision(6) : '–'}</td>`).join('') + '</tr>').join('');
}
function pick(g) {
  sel = g; plot();
  document.querySelectorAll('#list tr.sel').forEach(r => r.classList.remove('sel'));
  const row = document.getElementById('c' + g), list = document.getElementById('list'); if (row) { row.classList.add('sel'); list.scrollTop = row.offsetTop - 60; }
  const p = D.points.find(q => q.grasp === g); if (!p) return;
  document.getElementById('picked').textContent = `${p.grasp} ${p.label}: ${p.status}${p.reason ? ' (' + p.reason + ')' : ''}`;
  drawGrasp(p);
}
function drawGrasp(p) {
  const c = document.getElementById('grasp'), g = c.getContext('2d'), O = D.object, m = O.centre, sc = 190 / O.extent;
  const P = v => { const yaw = -0.8, pit = 0.5, u = [v[0] - m[0], v[1] - m[1], v[2] - m[2]];
    const x = u[0] * Math.cos(yaw) - u[1] * Math.sin(yaw), y = u[0] * Math.sin(yaw) + u[1] * Math.cos(yaw);
    return [c.width / 2 + x * sc, c.height / 2 - (y * Math.sin(pit) + u[2] * Math.cos(pit)) * sc]; };
  g.clearRect(0, 0, c.width, c.height); g.strokeStyle = '#555'; g.lineWidth = 1;
  O.segments.forEach(e => { const A = P(e.slice(0, 3)), B = P(e.slice(3)); g.beginPath(); g.moveTo(A[0], A[1]); g.lineTo(B[0], B[1]); g.stroke(); });
  const at = p.position, ap = p.approach || [0, 0, 1], cl = p.closing || [0, 1, 0], L = 0.25 * O.extent;
  const A = P(at), B = P([at[0] - ap[0] * L, at[1] - ap[1] * L, at[2] - ap[2] * L]);
  g.strokeStyle = '#d62728'; g.lineWidth = 3; g.beginPath(); g.moveTo(B[0], B[1]); g.lineTo(A[0], A[1]); g.stroke();
  const F1 = P([at[0] + cl[0] * L / 2, at[1] + cl[1] * L / 2, at[2] + cl[2] * L / 2]), F2 = P([at[0] - cl[0] * L / 2, at[1] - cl[1] * L / 2, at[2] - cl[2] * L / 2]);
  g.strokeStyle = '#2ca02c'; g.beginPath(); g.moveTo(F1[0], F1[1]); g.lineTo(F2[0], F2[1]); g.stroke();
  g.fillStyle = '#000'; g.beginPath(); g.arc(A[0], A[1], 4, 0, 7); g.fill();
}
xo.onchange = yo.onchange = plot; table(); plot(); if (D.knee) pick(D.knee);
"#;

/// Grasps per task a `robust` page lists at most: the ones of the largest
/// expected utility (the page says how many it left out; every grasp is in
/// the JSON and CSV).
pub const MAX_ROBUST_ROWS: usize = 2000;

fn cell(v: f64, d: usize) -> String {
    if v.is_finite() {
        format!("{v:.d$}")
    } else {
        "–".into()
    }
}

/// `report/index.html` of `robust`: per task the choices (nominal, by expected
/// utility, by CVaR), the rank agreement and the most sensitive keys, the
/// grasps' table (p_best per objective, p_front, p_infeasible, expected
/// utility, CVaR) and the two figures; with claims, how often each holds.
/// `figures`: per task the SVG texts (title, svg).
#[must_use]
pub fn robust_page(
    title: &str,
    reports: &[crate::pipeline::robust::RobustReport],
    figures: &[(String, Vec<(String, String)>)],
    claims: Option<&crate::pipeline::claims::ClaimsReport>,
) -> String {
    let mut body = String::new();
    let _ = write!(body, "<h1>{}</h1>", esc(title));
    if let Some(r) = reports.first() {
        let _ = write!(
            body,
            "<p class=meta>{} samples ({}, seed {}) &middot; varied: {} &middot; grasps: {} &middot; objectives {} (weights {:?}) &middot; postgrasp {}</p>",
            r.samples,
            esc(&r.design),
            r.seed,
            esc(&r.vary),
            esc(&r.grasp_set),
            esc(&r.objectives.iter().map(|o| o.name()).collect::<Vec<_>>().join(", ")),
            r.weights,
            env!("CARGO_PKG_VERSION")
        );
    }
    for r in reports {
        let name = |g: Option<usize>| {
            g.and_then(|g| r.grasps.iter().find(|s| s.grasp == g))
                .map_or_else(|| "none".to_string(), |s| format!("{} ({})", s.grasp, esc(&s.label)))
        };
        let _ = write!(
            body,
            "<section id=\"task-{}\"><h2>{}</h2><p class=verdict>nominal choice {}; robust choice by expected utility {}, by CVaR<sub>90</sub> of the cost {}; no grasp feasible in {:.1} % of the samples</p>",
            esc(&r.task),
            esc(&r.task),
            name(r.nominal_choice),
            name(r.robust_choice_expected_utility),
            name(r.robust_choice_cvar90),
            100.0 * r.p_no_feasible
        );
        body.push_str("<table><tr><th>objective</th><th>Kendall τ-b with the nominal ranking: mean</th><th>5 %</th><th>median</th><th>samples</th><th>most sensitive key</th></tr>");
        for (o, a) in &r.rank_agreement {
            let _ = write!(
                body,
                "<tr><td>{}</td><td class=num>{}</td><td class=num>{}</td><td class=num>{}</td><td class=num>{}</td><td>{}</td></tr>",
                esc(o),
                cell(a.mean, 3),
                cell(a.q05, 3),
                cell(a.q50, 3),
                a.samples,
                esc(r.most_sensitive_key.get(o).map_or("–", String::as_str))
            );
        }
        body.push_str("</table>");
        let objectives: Vec<String> = r.grasps.first().map(|g| g.p_best.keys().cloned().collect()).unwrap_or_default();
        let mut order: Vec<usize> = (0..r.grasps.len()).collect();
        if r.grasps.len() > MAX_ROBUST_ROWS {
            order.sort_by(|&a, &b| {
                r.grasps[b].expected_utility.total_cmp(&r.grasps[a].expected_utility).then(a.cmp(&b))
            });
            order.truncate(MAX_ROBUST_ROWS);
            order.sort_unstable();
            let _ = write!(
                body,
                "<p class=meta>{} grasps of the largest expected utility of {} (all are in robust_{}.json and .csv)</p>",
                MAX_ROBUST_ROWS,
                r.grasps.len(),
                esc(&r.task)
            );
        }
        body.push_str("<table class=robust><tr><th>grasp</th><th>label</th><th>nominal</th>");
        for o in &objectives {
            let _ = write!(body, "<th>p_best {}</th>", esc(o));
        }
        body.push_str("<th>p_front</th><th>p_infeasible</th><th>E[utility]</th><th>CVaR<sub>90</sub> cost</th></tr>");
        for &k in &order {
            let g = &r.grasps[k];
            let mark = |c: Option<usize>| if c == Some(g.grasp) { " best" } else { "" };
            let _ = write!(
                body,
                "<tr data-grasp=\"{}\"><td>{}</td><td>{}</td><td class=\"{}\">{}</td>",
                g.grasp,
                g.grasp,
                esc(&g.label),
                status_class(&g.nominal_status),
                esc(&g.nominal_status)
            );
            for o in &objectives {
                let _ = write!(body, "<td class=num>{}</td>", cell(g.p_best.get(o).copied().unwrap_or(f64::NAN), 3));
            }
            let _ = write!(
                body,
                "<td class=num>{}</td><td class=num>{}</td><td class=\"num{}\">{}</td><td class=\"num{}\">{}</td></tr>",
                cell(g.p_front, 3),
                cell(g.p_infeasible, 3),
                mark(r.robust_choice_expected_utility),
                cell(g.expected_utility, 4),
                mark(r.robust_choice_cvar90),
                cell(g.cvar90_cost, 4)
            );
        }
        body.push_str("</table>");
        figure_row(&mut body, figures, &r.task);
        body.push_str("</section>");
    }
    if let Some(c) = claims {
        let _ = write!(
            body,
            "<section id=claims><h2>Claims <small>{}</small></h2><p class=verdict>{} of {} hold in the nominal scene; samples by how many hold: {}</p><table class=claims><tr><th>task</th><th>objective</th><th>grasp</th><th>nominal</th><th>holds in</th></tr>",
            esc(&c.description),
            c.nominal_agreement,
            c.claims.len(),
            c.histogram.iter().enumerate().map(|(k, n)| format!("{k}: {n}")).collect::<Vec<_>>().join(", ")
        );
        for (i, x) in c.claims.iter().enumerate() {
            let _ = write!(
                body,
                "<tr data-claim=\"{i}\"><td>{}</td><td>{}</td><td>{}</td><td class=\"{}\">{}</td><td class=num>{:.1} %</td></tr>",
                esc(&x.claim.task),
                x.claim.objective.name(),
                x.claim.grasp,
                if x.nominal { "ok" } else { "bad" },
                if x.nominal { "holds" } else { "fails" },
                100.0 * x.holds
            );
        }
        body.push_str("</table></section>");
    }
    format!(
        "<!DOCTYPE html><html lang=en><head><meta charset=utf-8><title>postgrasp robust</title><style>{CSS}</style></head><body>{body}</body></html>\n"
    )
}

/// The object's outline for the pareto page's grasp view: line segments
/// `[x1, y1, z1, x2, y2, z2]` in the object frame (a box's 12 edges; a
/// cylinder's two rims of 32 sides and 4 lines along it; a sphere's three
/// great circles; a mesh's edges where its surface bends by more than 30°,
/// at most 4000), its bounding box's centre and largest edge.
fn outline(solid: &crate::model::Solid) -> serde_json::Value {
    use crate::model::Solid;
    use nalgebra::Vector3;
    let (size, centre) = solid.bounding_box();
    let circle = |r: f64, f: &dyn Fn(f64, f64) -> Vector3<f64>| -> Vec<[Vector3<f64>; 2]> {
        (0..32)
            .map(|k| {
                let (a, b) = [k, k + 1].map(|i| std::f64::consts::TAU * f64::from(i) / 32.0).into();
                [f(r * a.cos(), r * a.sin()), f(r * b.cos(), r * b.sin())]
            })
            .collect()
    };
    let segments: Vec<[Vector3<f64>; 2]> = match solid {
        Solid::Box { size } => {
            let h = size / 2.0;
            let v = |k: usize| {
                Vector3::new(
                    if k & 1 > 0 { h.x } else { -h.x },
                    if k & 2 > 0 { h.y } else { -h.y },
                    if k & 4 > 0 { h.z } else { -h.z },
                )
            };
            [(0, 1), (1, 3), (3, 2), (2, 0), (4, 5), (5, 7), (7, 6), (6, 4), (0, 4), (1, 5), (2, 6), (3, 7)]
                .iter()
                .map(|&(a, b)| [v(a), v(b)])
                .collect()
        }
        Solid::Cylinder { radius, length } => {
            let h = length / 2.0;
            let mut s = circle(*radius, &|x, y| Vector3::new(x, y, -h));
            s.extend(circle(*radius, &|x, y| Vector3::new(x, y, h)));
            s.extend(
                [(1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0)]
                    .map(|(x, y)| [Vector3::new(x * radius, y * radius, -h), Vector3::new(x * radius, y * radius, h)]),
            );
            s
        }
        Solid::Sphere { radius } => {
            let mut s = circle(*radius, &|x, y| Vector3::new(x, y, 0.0));
            s.extend(circle(*radius, &|x, y| Vector3::new(x, 0.0, y)));
            s.extend(circle(*radius, &|x, y| Vector3::new(0.0, x, y)));
            s
        }
        Solid::Mesh(m) => {
            let normal = |t: &[u32; 3]| {
                let [a, b, c] = t.map(|i| m.vertices[i as usize]);
                (b - a).cross(&(c - a)).normalize()
            };
            let mut faces: std::collections::BTreeMap<(u32, u32), Vec<usize>> = std::collections::BTreeMap::new();
            for (k, t) in m.triangles.iter().enumerate() {
                for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
                    faces.entry((a.min(b), a.max(b))).or_default().push(k);
                }
            }
            let bend = 30f64.to_radians().cos();
            faces
                .iter()
                .filter(|(_, f)| f.len() != 2 || normal(&m.triangles[f[0]]).dot(&normal(&m.triangles[f[1]])) < bend)
                .take(4000)
                .map(|(&(a, b), _)| [m.vertices[a as usize].coords, m.vertices[b as usize].coords])
                .collect()
        }
    };
    let round = |x: f64| (x * 1e6).round() / 1e6;
    let lines: Vec<[f64; 6]> = segments.iter().map(|[a, b]| [a.x, a.y, a.z, b.x, b.y, b.z].map(round)).collect();
    let middle = [centre.x, centre.y, centre.z].map(round);
    serde_json::json!({ "segments": lines, "centre": middle, "extent": size.max() })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::frame_placement;
    use crate::model::{ChainOptions, Data};
    use crate::spatial::Pose;
    use nalgebra::{Quaternion, Translation3, Unit, Vector3};

    /// The grasp view's outline of a box, given as a box and as its 12-triangle
    /// mesh (offset from its frame): the same 12 edges, each as long as the box's
    /// sides (4 of each), the face diagonals of the mesh left out (flat there).
    #[test]
    fn a_box_and_its_mesh_have_the_same_outline() {
        let size = [0.5, 0.15, 0.2];
        let mut p = Vec::new();
        for k in 0..8usize {
            p.push([
                0.3 + if k & 1 > 0 { 0.25 } else { -0.25 },
                if k & 2 > 0 { 0.075 } else { -0.075 },
                if k & 4 > 0 { 0.1 } else { -0.1 },
            ]);
        }
        let t = [
            [0, 2, 1],
            [1, 2, 3],
            [4, 5, 6],
            [5, 7, 6],
            [0, 1, 4],
            [1, 5, 4],
            [2, 6, 3],
            [3, 6, 7],
            [0, 4, 2],
            [2, 4, 6],
            [1, 3, 5],
            [3, 7, 5],
        ];
        let mesh = crate::model::TriMesh::from_parts(std::path::Path::new("box"), &p, &t, 1.0).unwrap();
        let of_mesh = outline(&crate::model::Solid::Mesh(mesh));
        let lengths = |v: &serde_json::Value| {
            let mut l: Vec<f64> = v["segments"]
                .as_array()
                .unwrap()
                .iter()
                .map(|s| {
                    let s: Vec<f64> = s.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
                    ((s[3] - s[0]).powi(2) + (s[4] - s[1]).powi(2) + (s[5] - s[2]).powi(2)).sqrt()
                })
                .collect();
            l.sort_by(f64::total_cmp);
            l
        };
        let want: Vec<f64> = [size[1]; 4].into_iter().chain([size[2]; 4]).chain([size[0]; 4]).collect();
        for v in [&outline(&crate::model::Solid::Box { size: size.into() }), &of_mesh] {
            let got = lengths(v);
            assert_eq!(got.len(), 12, "{v}");
            assert!(got.iter().zip(&want).all(|(a, b)| (a - b).abs() < 1e-9), "{got:?}");
        }
        assert_eq!(of_mesh["centre"], serde_json::json!([0.3, 0.0, 0.0]));
    }

    fn pose_of(a: &serde_json::Value) -> Pose {
        let v: Vec<f64> = a.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
        let q = UnitQuaternion::from_quaternion(Quaternion::new(v[6], v[3], v[4], v[5]));
        Pose::from_parts(Translation3::new(v[0], v[1], v[2]), q.to_rotation_matrix())
    }

    /// The page's model composed link by link (as its script does) puts every
    /// link where the chain's forward kinematics does, for a base at the URDF's
    /// root and for one inside the tree (links reached by walking up, their
    /// joints inverted), to the page's rounding.
    #[test]
    fn the_page_model_places_every_link_as_the_chain_does() {
        let tree = RobotTree::from_file("urdf/baxter.urdf").unwrap();
        for base in ["base", "left_arm_mount", "left_lower_elbow"] {
            let chain = Chain::new(&tree, base, "left_gripper", &ChainOptions::default()).unwrap();
            let q: Vec<f64> = (0..chain.nv()).map(|i| 0.3 - 0.17 * i as f64).collect();
            let m = robot_model(&tree, &chain);
            let links = m["links"].as_array().unwrap();
            assert_eq!(links.len(), tree.links.len(), "{base}: every link reached");
            let mut poses: Vec<Pose> = Vec::new();
            let mut data = Data::new(&chain);
            let mut checked = 0;
            for l in links {
                let x = if l["from"].as_i64() == Some(-1) {
                    Pose::identity()
                } else {
                    let axis: Vec<f64> = l["ax"].as_array().unwrap().iter().map(|a| a.as_f64().unwrap()).collect();
                    let axis = Unit::new_normalize(Vector3::new(axis[0], axis[1], axis[2]));
                    let v = usize::try_from(l["qi"].as_i64().unwrap()).map_or(0.0, |i| q[i]);
                    let motion = match l["k"].as_str().unwrap() {
                        "r" => {
                            Pose::from_parts(Translation3::identity(), nalgebra::Rotation3::from_axis_angle(&axis, v))
                        }
                        "p" => {
                            Pose::from_parts(Translation3::from(axis.into_inner() * v), nalgebra::Rotation3::identity())
                        }
                        _ => Pose::identity(),
                    };
                    let j = pose_of(&l["o"]) * motion;
                    let j = if l["up"].as_bool().unwrap() { j.inverse() } else { j };
                    poses[usize::try_from(l["from"].as_i64().unwrap()).unwrap()] * j
                };
                let name = l["name"].as_str().unwrap();
                if let Ok(f) = chain.frame_id(name) {
                    let fk = frame_placement(&chain, &mut data, &q, f);
                    let d = (fk.translation.vector - x.translation.vector).norm();
                    let r = (fk.rotation.inverse() * x.rotation).angle();
                    assert!(d < 1e-5 && r < 1e-5, "{base}: link {name} off by {d:.2e} m, {r:.2e} rad");
                    checked += 1;
                }
                poses.push(x);
            }
            assert!(checked > 10, "{base}: {checked} links compared");
            // The tip closes the way from the base.
            let sk = m["skeleton"].as_array().unwrap();
            assert_eq!(sk[0].as_u64(), Some(0));
            assert_eq!(sk.last().and_then(serde_json::Value::as_u64), m["tip"].as_u64());
        }
    }
}
