//! `report/index.html`: one self-contained page per run set (no network: inline
//! CSS, SVG, data and a small hand-written script) that opens from `file://`.
//! Per task the metrics table with statuses, the figures, the best grasps and
//! the verdict; with a sweep the simulation table; and a 3D replay of every
//! run that has waypoints (the arm as a chain of segments between its joints'
//! origins, the table, the object; play, pause, scrub; the torques over time
//! with the time cursor).

use std::fmt::Write as _;

use nalgebra::UnitQuaternion;
use serde_json::json;

use crate::kinematics::forward_kinematics;
use crate::pipeline::{Inputs, RunResult, TaskOutcome};
use crate::sim::SimSummary;

/// Frames per second of a replay at most (waypoints are decimated to it).
pub const REPLAY_FPS: f64 = 25.0;
/// Frames of one replay at most (longer runs are decimated further).
pub const MAX_FRAMES: usize = 600;

fn esc(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// Numbers rounded for the page (a replay needs 0.1 mm, not 17 digits).
fn r6(x: f64) -> f64 {
    (x * 1e6).round() / 1e6
}

/// A run's replay: times, per frame the arm's joint origins (base frame) and the
/// object's pose, and the joint torques.
fn replay(inputs: &Inputs, r: &RunResult) -> Option<serde_json::Value> {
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
    let chain = &inputs.setup.chain;
    let mut data = crate::model::Data::new(chain);
    let (mut t, mut arm, mut obj) = (vec![], vec![], vec![]);
    for &k in &picks {
        let x = &w[k];
        t.push(r6(x.t));
        let poses = forward_kinematics(chain, &mut data, &x.q);
        let mut pts: Vec<f64> = vec![0.0, 0.0, 0.0];
        for p in poses {
            pts.extend(p.translation.vector.iter().map(|v| r6(*v)));
        }
        let tool = x.base_from_grasp.translation.vector;
        pts.extend(tool.iter().map(|v| r6(*v)));
        arm.push(pts);
        let q = UnitQuaternion::from_rotation_matrix(&x.base_from_object.rotation);
        let c = x.base_from_object.translation.vector;
        obj.push(vec![r6(c.x), r6(c.y), r6(c.z), r6(q.i), r6(q.j), r6(q.k), r6(q.w)]);
    }
    let tau: Vec<Vec<f64>> = w.iter().map(|x| x.tau.iter().map(|v| r6(*v)).collect()).collect();
    let tt: Vec<f64> = w.iter().map(|x| r6(x.t)).collect();
    Some(json!({ "t": t, "arm": arm, "object": obj, "tau_t": tt, "tau": tau }))
}

fn status_class(label: &str) -> &'static str {
    match label {
        "ok" => "ok",
        "interrupted" => "warn",
        _ => "bad",
    }
}

/// The page. `figures`: per task the SVG texts to show (title, svg).
#[must_use]
pub fn index(
    inputs: &Inputs,
    outcomes: &[TaskOutcome],
    figures: &[(String, Vec<(String, String)>)],
    sims: Option<&[SimSummary]>,
) -> String {
    let s = &inputs.setup.scene;
    let o = &s.object;
    let joints = inputs.setup.chain.joint_names();
    let mut runs = Vec::new();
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
        for r in &out.runs {
            let best = |b: Option<usize>| if b == Some(r.grasp) { " best" } else { "" };
            let m = r.metrics.as_ref();
            let f = |v: Option<f64>, d: usize| v.map_or_else(|| "–".to_string(), |x| format!("{x:.d$}"));
            let peak = m.map(|m| m.peak_torque_fraction.iter().copied().fold(0.0, f64::max));
            let label = r.status.label();
            let run_id = runs.len();
            let has_replay = match replay(inputs, r) {
                Some(v) => {
                    runs.push(
                        json!({ "task": task.name, "grasp": r.grasp, "label": r.label, "status": label, "data": v }),
                    );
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
                status_class(label),
                esc(&r.status.describe()),
                esc(&r.status.describe()),
                if has_replay { format!("<button onclick=\"pick({run_id})\">replay</button>") } else { String::new() }
            );
        }
        body.push_str("</table>");
        if let Some((_, figs)) = figures.iter().find(|(t, _)| *t == task.name) {
            body.push_str("<div class=figs>");
            for (title, svg) in figs {
                let _ =
                    write!(body, "<figure><div class=svg>{svg}</div><figcaption>{}</figcaption></figure>", esc(title));
            }
            body.push_str("</div>");
        }
        body.push_str("</section>");
    }
    if let Some(sims) = sims {
        body.push_str("<section id=simulation><h2>Simulation <small>rapier3d-f64, computed torque</small></h2><table><tr><th>task</th><th>grasp</th><th>tracking (rad)</th><th>object path (m)</th><th>placed (m)</th><th>max rel RMS Δτ</th><th>saturated steps</th><th>slip (mm)</th><th>status</th></tr>");
        for m in sims {
            let rel = m.rel_rms_tau_diff.iter().copied().fold(0.0, f64::max);
            let label = m.status.label();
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
        "object": { "size": o.size.as_slice() },
        "joints": joints,
    });
    let data = json!({ "scene": scene, "runs": runs });
    let data = serde_json::to_string(&data).unwrap_or_else(|_| "{}".into()).replace("</", "<\\/");
    format!(
        "<!DOCTYPE html><html lang=en><head><meta charset=utf-8><title>postgrasp report</title><style>{CSS}</style></head><body>{body}\
<section id=replay><h2>Replay <small id=rtitle>pick a run</small></h2><div class=player><canvas id=view width=640 height=480></canvas>\
<div><canvas id=torque width=560 height=300></canvas><div class=controls><button id=play>play</button> <input id=scrub type=range min=0 max=1000 value=0> <span id=clock>0.00 s</span></div>\
<p class=hint>drag to turn the view; the recording (MCAP) of a simulated run opens in Foxglove: docs/recordings.md</p></div></div></section>\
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
let run = null, frame = 0, playing = false, yaw = -0.9, pitch = 0.45, last = 0, tnow = 0;
function rot(p){const cy=Math.cos(yaw),sy=Math.sin(yaw),cp=Math.cos(pitch),sp=Math.sin(pitch);
 const x=p[0]*cy-p[1]*sy, y=p[0]*sy+p[1]*cy; return [x, y*cp-p[2]*sp, y*sp+p[2]*cp];}
function proj(p){const r=rot([p[0]-0.5,p[1]-0.2,p[2]-0.1]);const s=330;return [view.width/2+r[0]*s, view.height/2-r[2]*s, r[1]];}
function qrot(q,v){const [x,y,z,w]=q;const ix=w*v[0]+y*v[2]-z*v[1],iy=w*v[1]+z*v[0]-x*v[2],iz=w*v[2]+x*v[1]-y*v[0],iw=-x*v[0]-y*v[1]-z*v[2];
 return [ix*w+iw*-x+iy*-z-iz*-y, iy*w+iw*-y+iz*-x-ix*-z, iz*w+iw*-z+ix*-y-iy*-x];}
function boxFaces(c,half,q){const P=[];for(let k=0;k<8;k++){const v=[(k&1?1:-1)*half[0],(k&2?1:-1)*half[1],(k&4?1:-1)*half[2]];
 const r=q?qrot(q,v):v;P.push([c[0]+r[0],c[1]+r[1],c[2]+r[2]]);}
 return [[0,1,3,2],[4,5,7,6],[0,1,5,4],[2,3,7,6],[0,2,6,4],[1,3,7,5]].map(f=>f.map(i=>P[i]));}
function drawFaces(faces,fill){faces.map(f=>({f, d: f.map(p=>proj(p)[2]).reduce((a,b)=>a+b)/4})).sort((a,b)=>b.d-a.d).forEach(({f})=>{
 g.beginPath();f.forEach((p,i)=>{const s=proj(p);i?g.lineTo(s[0],s[1]):g.moveTo(s[0],s[1]);});g.closePath();g.fillStyle=fill;g.fill();g.lineWidth=1;g.strokeStyle='#555';g.stroke();});}
function draw(){g.clearRect(0,0,view.width,view.height);const T=D.scene.table;
 drawFaces(boxFaces(T.position,T.size.map(x=>x/2),null),'rgba(190,160,120,0.55)');
 if(!run){return;} const d=run.data, k=Math.min(frame,d.t.length-1), a=d.arm[k];
 drawFaces(boxFaces(d.object[k].slice(0,3),D.scene.object.size.map(x=>x/2),d.object[k].slice(3)),'rgba(70,130,200,0.8)');
 g.lineCap='round';g.lineJoin='round';g.strokeStyle='#c0392b';g.lineWidth=9;g.beginPath();
 for(let i=0;i<a.length;i+=3){const s=proj([a[i],a[i+1],a[i+2]]);i?g.lineTo(s[0],s[1]):g.moveTo(s[0],s[1]);}g.stroke();
 g.fillStyle='#222';for(let i=0;i<a.length;i+=3){const s=proj([a[i],a[i+1],a[i+2]]);g.beginPath();g.arc(s[0],s[1],4,0,7);g.fill();}
 tnow=d.t[k];document.getElementById('clock').textContent=tnow.toFixed(2)+' s';drawTorque();}
function drawTorque(){h.clearRect(0,0,tq.width,tq.height);if(!run)return;const d=run.data,n=d.tau[0].length;
 let lo=Infinity,hi=-Infinity;d.tau.forEach(r=>r.forEach(v=>{lo=Math.min(lo,v);hi=Math.max(hi,v);}));if(hi-lo<1e-9){hi=lo+1;}
 const t0=d.tau_t[0],t1=d.tau_t[d.tau_t.length-1],X=t=>40+(t-t0)/(t1-t0)*(tq.width-50),Y=v=>tq.height-20-(v-lo)/(hi-lo)*(tq.height-30);
 const colours=['#1f77b4','#ff7f0e','#2ca02c','#d62728','#9467bd','#8c564b','#e377c2','#7f7f7f'];
 for(let j=0;j<n;j++){h.strokeStyle=colours[j%8];h.lineWidth=1.5;h.beginPath();d.tau.forEach((r,i)=>{i?h.lineTo(X(d.tau_t[i]),Y(r[j])):h.moveTo(X(d.tau_t[i]),Y(r[j]));});h.stroke();
  h.fillStyle=colours[j%8];h.fillText(D.scene.joints[j]||('j'+j),X(t0)+4+70*j%490,12+12*Math.floor(70*j/490));}
 h.strokeStyle='#000';h.beginPath();h.moveTo(X(tnow),10);h.lineTo(X(tnow),tq.height-20);h.stroke();
 h.fillStyle='#444';h.fillText(hi.toFixed(1)+' N·m',2,20);h.fillText(lo.toFixed(1),2,tq.height-22);h.fillText('τ over the task (s)',tq.width/2-40,tq.height-4);}
function show(i){run=D.runs[i];frame=0;document.getElementById('rtitle').textContent=run.task+', grasp '+run.grasp+' ('+run.label+'): '+run.status;
 document.querySelectorAll('tr.sel').forEach(r=>r.classList.remove('sel'));const row=document.querySelector('tr[data-run="'+i+'"]');if(row)row.classList.add('sel');
 document.getElementById('scrub').value=0;draw();}
function pick(i){show(i);document.getElementById('replay').scrollIntoView();}
document.getElementById('scrub').oninput=e=>{if(!run)return;frame=Math.round(e.target.value/1000*(run.data.t.length-1));draw();};
document.getElementById('play').onclick=()=>{playing=!playing;document.getElementById('play').textContent=playing?'pause':'play';last=performance.now();if(playing)requestAnimationFrame(tick);};
function tick(now){if(!playing||!run)return;const d=run.data;const dt=(now-last)/1000;last=now;tnow+=dt;if(tnow>d.t[d.t.length-1])tnow=d.t[0];
 let k=0;while(k<d.t.length-1&&d.t[k+1]<=tnow)k++;frame=k;document.getElementById('scrub').value=Math.round(1000*k/(d.t.length-1));draw();tnow=Math.max(tnow,d.t[k]);requestAnimationFrame(tick);}
let drag=null;view.onmousedown=e=>drag=[e.clientX,e.clientY];window.onmouseup=()=>drag=null;
window.onmousemove=e=>{if(!drag)return;yaw+=(e.clientX-drag[0])*0.01;pitch=Math.max(-1.5,Math.min(1.5,pitch+(e.clientY-drag[1])*0.01));drag=[e.clientX,e.clientY];draw();};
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
pub fn pareto_page(report: &serde_json::Value, object_size: [f64; 3], title: &str) -> String {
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
        "weighted": report["weighted_sum_choice"], "knee": report["knee"], "points": points, "object": object_size,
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
  const c = document.getElementById('grasp'), g = c.getContext('2d'), s = D.object.map(x => x / 2), sc = 260 / Math.max(...D.object) * 1.2;
  const P = v => { const yaw = -0.8, pit = 0.5, x = v[0] * Math.cos(yaw) - v[1] * Math.sin(yaw), y = v[0] * Math.sin(yaw) + v[1] * Math.cos(yaw);
    return [c.width / 2 + x * sc, c.height / 2 - (y * Math.sin(pit) + v[2] * Math.cos(pit)) * sc]; };
  g.clearRect(0, 0, c.width, c.height); g.strokeStyle = '#555'; g.lineWidth = 1;
  const E = [[0,1],[1,3],[3,2],[2,0],[4,5],[5,7],[7,6],[6,4],[0,4],[1,5],[2,6],[3,7]];
  const V = [...Array(8).keys()].map(k => [(k & 1 ? 1 : -1) * s[0], (k & 2 ? 1 : -1) * s[1], (k & 4 ? 1 : -1) * s[2]]);
  E.forEach(([a, b]) => { const A = P(V[a]), B = P(V[b]); g.beginPath(); g.moveTo(A[0], A[1]); g.lineTo(B[0], B[1]); g.stroke(); });
  const at = p.position, ap = p.approach || [0, 0, 1], cl = p.closing || [0, 1, 0], L = 0.25 * Math.max(...D.object);
  const A = P(at), B = P([at[0] - ap[0] * L, at[1] - ap[1] * L, at[2] - ap[2] * L]);
  g.strokeStyle = '#d62728'; g.lineWidth = 3; g.beginPath(); g.moveTo(B[0], B[1]); g.lineTo(A[0], A[1]); g.stroke();
  const F1 = P([at[0] + cl[0] * L / 2, at[1] + cl[1] * L / 2, at[2] + cl[2] * L / 2]), F2 = P([at[0] - cl[0] * L / 2, at[1] - cl[1] * L / 2, at[2] - cl[2] * L / 2]);
  g.strokeStyle = '#2ca02c'; g.beginPath(); g.moveTo(F1[0], F1[1]); g.lineTo(F2[0], F2[1]); g.stroke();
  g.fillStyle = '#000'; g.beginPath(); g.arc(A[0], A[1], 4, 0, 7); g.fill();
}
xo.onchange = yo.onchange = plot; table(); plot(); if (D.knee) pick(D.knee);
"#;
