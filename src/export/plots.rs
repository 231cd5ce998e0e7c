//! Figures (plotters), each rendered twice from one drawing function: SVG (text
//! as text) and PNG (text rasterised with the embedded DejaVu Sans).

use crate::metrics::objective::{Objective, Values};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::colors::colormaps::ViridisRGB;

const FONT: &str = "sans-serif";
static FONT_ONCE: std::sync::Once = std::sync::Once::new();

fn register_font() {
    FONT_ONCE.call_once(|| {
        // The bytes are a valid font shipped with the crate; failure would be a build defect.
        let _ = plotters::style::register_font(FONT, FontStyle::Normal, include_bytes!("../../assets/DejaVuSans.ttf"));
    });
}

/// A figure as SVG text and PNG bytes.
pub struct Figure {
    /// SVG text.
    pub svg: String,
    /// PNG bytes.
    pub png: Vec<u8>,
}

type DrawResult = Result<(), String>;

/// A figure that can draw itself on any plotters backend.
trait Drawable {
    fn size(&self) -> (u32, u32);
    fn draw<DB: DrawingBackend>(&self, root: DrawingArea<DB, Shift>) -> DrawResult;
}

fn render(fig: &impl Drawable) -> Result<Figure, String> {
    register_font();
    let size = fig.size();
    let mut svg = String::new();
    fig.draw(SVGBackend::with_string(&mut svg, size).into_drawing_area())?;
    let mut buf = vec![0u8; (size.0 * size.1 * 3) as usize];
    fig.draw(BitMapBackend::with_buffer(&mut buf, size).into_drawing_area())?;
    let mut png = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut png, size.0, size.1);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        enc.set_compression(png::Compression::Default);
        let mut w = enc.write_header().map_err(|e| e.to_string())?;
        w.write_image_data(&buf).map_err(|e| e.to_string())?;
    }
    Ok(Figure { svg, png })
}

/// An axis range from data bounds: widened when empty, degenerate or non-finite
/// (plotters would search ticks forever on an infinite range).
fn finite_range(lo: f64, hi: f64) -> (f64, f64) {
    if !(lo.is_finite() && hi.is_finite()) {
        (0.0, 1.0)
    } else if lo < hi {
        (lo, hi)
    } else {
        (lo - 0.5, lo + 0.5)
    }
}

fn e<E: std::fmt::Debug>(x: E) -> String {
    format!("{x:?}")
}

/// The label of the bar at `x` (an integer position into `labels`), empty between bars.
fn label_at(labels: &[String], x: f64) -> String {
    let k = x.round();
    if (x - k).abs() < 1e-6 && k >= 0.0 {
        labels.get(k as usize).cloned().unwrap_or_default()
    } else {
        String::new()
    }
}

/// The series' legend on `chart` at `position` in a `font`-point face, then the figure presented.
fn legend_and_present<'a, DB: DrawingBackend + 'a, CT: plotters::coord::CoordTranslate>(
    chart: &mut ChartContext<'a, DB, CT>,
    root: &DrawingArea<DB, Shift>,
    position: SeriesLabelPosition,
    font: u32,
) -> DrawResult {
    chart
        .configure_series_labels()
        .position(position)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font((FONT, font))
        .draw()
        .map_err(e)?;
    root.present().map_err(e)
}

/// The paper's Fig. 4: effective mass (colour, kg) over waypoint (x) and grasp (y).
pub fn effective_mass_heatmap(title: &str, grasps: &[usize], rows: &[Vec<f64>]) -> Result<Figure, String> {
    render(&Heatmap { title, grasps, rows, bar_label: "effective mass (kg)" })
}

/// Effective mass relative to the mean over grasps at each waypoint: shows how
/// the grasp changes m_e where the motion direction dominates the absolute value.
pub fn relative_effective_mass_heatmap(title: &str, grasps: &[usize], rows: &[Vec<f64>]) -> Result<Figure, String> {
    let n = rows.iter().map(Vec::len).max().unwrap_or(0);
    let mean: Vec<f64> = (0..n)
        .map(|k| {
            let vals: Vec<f64> = rows.iter().filter_map(|r| r.get(k)).copied().filter(|x| x.is_finite()).collect();
            vals.iter().sum::<f64>() / vals.len().max(1) as f64
        })
        .collect();
    let rel: Vec<Vec<f64>> = rows.iter().map(|r| r.iter().zip(&mean).map(|(x, m)| x / m).collect()).collect();
    render(&Heatmap { title, grasps, rows: &rel, bar_label: "m_e / mean over grasps" })
}

struct Heatmap<'a> {
    title: &'a str,
    grasps: &'a [usize],
    rows: &'a [Vec<f64>],
    bar_label: &'a str,
}

impl Drawable for Heatmap<'_> {
    fn size(&self) -> (u32, u32) {
        (1000, 560)
    }

    fn draw<DB: DrawingBackend>(&self, root: DrawingArea<DB, Shift>) -> DrawResult {
        let (grasps, rows) = (self.grasps, self.rows);
        let finite = rows.iter().flatten().copied().filter(|x| x.is_finite());
        let (lo, hi) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| (a.min(x), b.max(x)));
        let (lo, hi) = finite_range(lo, hi);
        let n_wp = rows.iter().map(Vec::len).max().unwrap_or(1).max(2);
        root.fill(&WHITE).map_err(e)?;
        let root = root.titled(self.title, (FONT, 22)).map_err(e)?;
        let (main, bar) = root.split_horizontally(self.size().0 - 150);
        let mut chart = ChartBuilder::on(&main)
            .margin(12)
            .x_label_area_size(48)
            .y_label_area_size(60)
            .build_cartesian_2d(-0.5f64..(n_wp as f64 - 0.5), 0.5f64..(grasps.len() as f64 + 0.5))
            .map_err(e)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("waypoint along the post-grasp trajectory")
            .x_label_formatter(&|x| format!("{x:.0}"))
            .y_desc("grasp")
            .y_labels(grasps.len())
            .y_label_formatter(&|y| {
                let i = y.round() as usize;
                if (y - y.round()).abs() < 1e-6 && i >= 1 && i <= grasps.len() {
                    grasps[i - 1].to_string()
                } else {
                    String::new()
                }
            })
            .label_style((FONT, 15))
            .axis_desc_style((FONT, 17))
            .draw()
            .map_err(e)?;
        for (gi, row) in rows.iter().enumerate() {
            let y = gi as f64 + 1.0;
            chart
                .draw_series(row.iter().enumerate().map(|(k, &m)| {
                    let c =
                        if m.is_finite() { ViridisRGB.get_color_normalized(m, lo, hi) } else { RGBColor(255, 0, 255) };
                    Rectangle::new([(k as f64 - 0.5, y - 0.5), (k as f64 + 0.5, y + 0.5)], c.filled())
                }))
                .map_err(e)?;
        }
        let mut cb = ChartBuilder::on(&bar)
            .margin_top(12)
            .margin_bottom(60)
            .margin_right(20)
            .y_label_area_size(80)
            .build_cartesian_2d(0f64..1f64, lo..hi)
            .map_err(e)?;
        cb.configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .y_desc(self.bar_label)
            .y_label_formatter(&|v| format!("{v:.3}"))
            .label_style((FONT, 14))
            .axis_desc_style((FONT, 16))
            .draw()
            .map_err(e)?;
        let steps = 100;
        cb.draw_series((0..steps).map(|i| {
            let a = lo + (hi - lo) * i as f64 / steps as f64;
            let b = lo + (hi - lo) * (i + 1) as f64 / steps as f64;
            Rectangle::new([(0.0, a), (1.0, b)], ViridisRGB.get_color_normalized(a, lo, hi).filled())
        }))
        .map_err(e)?;
        root.present().map_err(e)?;
        Ok(())
    }
}

/// The paper's Fig. 5: normalised TOV, joint effort and effective mass against grasp number.
pub fn normalised_metrics(title: &str, grasps: &[usize], normalised: &[Option<Values>]) -> Result<Figure, String> {
    render(&MetricsPlot { title, grasps, normalised })
}

struct MetricsPlot<'a> {
    title: &'a str,
    grasps: &'a [usize],
    normalised: &'a [Option<Values>],
}

impl Drawable for MetricsPlot<'_> {
    fn size(&self) -> (u32, u32) {
        (900, 520)
    }

    fn draw<DB: DrawingBackend>(&self, root: DrawingArea<DB, Shift>) -> DrawResult {
        let gmin = self.grasps.iter().copied().min().unwrap_or(1) as f64;
        let gmax = self.grasps.iter().copied().max().unwrap_or(1) as f64;
        let lo = self
            .normalised
            .iter()
            .flatten()
            .flat_map(|v| Objective::PAPER.map(|o| v[o]))
            .filter(|x| x.is_finite())
            .fold(1.0f64, f64::min);
        let ymin = ((lo - 0.05) * 20.0).floor() / 20.0;
        root.fill(&WHITE).map_err(e)?;
        let root = root.titled(self.title, (FONT, 22)).map_err(e)?;
        let mut chart = ChartBuilder::on(&root)
            .margin(14)
            .x_label_area_size(48)
            .y_label_area_size(70)
            .build_cartesian_2d((gmin - 0.3)..(gmax + 0.3), ymin.min(0.9)..1.02f64)
            .map_err(e)?;
        chart
            .configure_mesh()
            .x_desc("grasp number")
            .y_desc("metric / max over grasps")
            .x_labels(self.grasps.len().min(20))
            .x_label_formatter(&|x| if (x - x.round()).abs() < 1e-6 { format!("{:.0}", x) } else { String::new() })
            .y_label_formatter(&|y| format!("{y:.2}"))
            .label_style((FONT, 15))
            .axis_desc_style((FONT, 17))
            .draw()
            .map_err(e)?;
        let series = [
            ("H_TOV (manipulability, higher is better)", Objective::Tov),
            ("H_TME (joint effort)", Objective::Tme),
            ("H_TEM (effective mass)", Objective::Tem),
        ];
        for (label, o) in series {
            let colour = objective_colour(o);
            let pts: Vec<(f64, f64)> =
                self.grasps.iter().zip(self.normalised).filter_map(|(&g, v)| v.map(|v| (g as f64, v[o]))).collect();
            chart
                .draw_series(LineSeries::new(pts.clone(), colour.stroke_width(2)))
                .map_err(e)?
                .label(label)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], colour.stroke_width(3)));
            chart.draw_series(pts.iter().map(|&p| Circle::new(p, 4, colour.filled()))).map_err(e)?;
        }
        legend_and_present(&mut chart, &root, SeriesLabelPosition::LowerRight, 15)
    }
}

/// Applied torque (simulation) against the analytic feed-forward, one panel per joint.
pub fn torque_comparison(
    title: &str,
    joints: &[&str],
    t: &[f64],
    applied: &[Vec<f64>],
    analytic: &[Vec<f64>],
) -> Result<Figure, String> {
    render(&TorquePlot { title, joints, t, applied, analytic })
}

struct TorquePlot<'a> {
    title: &'a str,
    joints: &'a [&'a str],
    t: &'a [f64],
    /// Per joint, per sample.
    applied: &'a [Vec<f64>],
    analytic: &'a [Vec<f64>],
}

impl Drawable for TorquePlot<'_> {
    fn size(&self) -> (u32, u32) {
        (1200, 1000)
    }

    fn draw<DB: DrawingBackend>(&self, root: DrawingArea<DB, Shift>) -> DrawResult {
        root.fill(&WHITE).map_err(e)?;
        let root = root.titled(self.title, (FONT, 22)).map_err(e)?;
        let panels = root.split_evenly((4, 2));
        let t_end = self.t.last().copied().unwrap_or(1.0).max(1e-9);
        for (i, panel) in panels.iter().enumerate() {
            if i >= self.joints.len() {
                // Legend panel.
                let style = (FONT, 17).into_text_style(panel);
                panel.draw(&PathElement::new(vec![(40, 60), (90, 60)], BLUE.stroke_width(3))).map_err(e)?;
                panel.draw(&Text::new("applied (simulation)", (100, 50), style.clone())).map_err(e)?;
                panel.draw(&PathElement::new(vec![(40, 100), (90, 100)], RED.stroke_width(2))).map_err(e)?;
                panel.draw(&Text::new("analytic RNEA(q_ref, v_ref, a_ref)", (100, 90), style.clone())).map_err(e)?;
                panel.draw(&Text::new("time in s, torque in N·m", (40, 140), style)).map_err(e)?;
                continue;
            }
            let (lo, hi) = self.applied[i]
                .iter()
                .chain(&self.analytic[i])
                .filter(|x| x.is_finite())
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
            let (lo, hi) = finite_range(lo, hi);
            let pad = ((hi - lo) * 0.08).max(1e-3);
            let decimals = (2.0 - (hi - lo + 2.0 * pad).log10().floor()).clamp(0.0, 6.0) as usize;
            let mut chart = ChartBuilder::on(panel)
                .caption(self.joints[i], (FONT, 16))
                .margin(8)
                .x_label_area_size(28)
                .y_label_area_size(55)
                .build_cartesian_2d(0.0..t_end, (lo - pad)..(hi + pad))
                .map_err(e)?;
            chart
                .configure_mesh()
                .x_labels(6)
                .y_labels(5)
                .x_label_formatter(&|x| format!("{x:.0}"))
                .y_label_formatter(&|y| format!("{y:.decimals$}"))
                .label_style((FONT, 12))
                .draw()
                .map_err(e)?;
            chart
                .draw_series(LineSeries::new(
                    self.t.iter().copied().zip(self.applied[i].iter().copied()),
                    BLUE.stroke_width(3),
                ))
                .map_err(e)?;
            chart
                .draw_series(LineSeries::new(
                    self.t.iter().copied().zip(self.analytic[i].iter().copied()),
                    RED.stroke_width(1),
                ))
                .map_err(e)?;
        }
        root.present().map_err(e)?;
        Ok(())
    }
}

/// One candidate in the Pareto figures: label, minimised costs, rank, supported.
pub struct ParetoPoint {
    /// Label drawn beside the point.
    pub label: String,
    /// Minimised costs, one per objective.
    pub cost: Vec<f64>,
    /// Pareto rank (0 = front).
    pub rank: usize,
    /// Whether some weighted sum selects it.
    pub supported: bool,
}

/// Finite range of cost `k` over the candidates.
fn cost_range(points: &[ParetoPoint], k: usize) -> (f64, f64) {
    let (lo, hi) = points
        .iter()
        .map(|p| p.cost[k])
        .filter(|x| x.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| (a.min(x), b.max(x)));
    finite_range(lo, hi)
}

/// Every 2D projection of the candidates' costs (one panel per pair of
/// objectives, three to a row), the front highlighted (filled: supported; ring:
/// Pareto-optimal but no weighted sum selects it). `names` labels the costs.
pub fn pareto_projections(title: &str, names: &[&str], points: &[ParetoPoint]) -> Result<Figure, String> {
    render(&Projections { title, names, points })
}

struct Projections<'a> {
    title: &'a str,
    names: &'a [&'a str],
    points: &'a [ParetoPoint],
}

impl Projections<'_> {
    fn pairs(&self) -> Vec<(usize, usize)> {
        let k = self.names.len();
        (0..k).flat_map(|a| (a + 1..k).map(move |b| (a, b))).collect()
    }
}

impl Drawable for Projections<'_> {
    fn size(&self) -> (u32, u32) {
        let n = self.pairs().len().max(1);
        (500 * n.min(3) as u32, 40 + 480 * n.div_ceil(3) as u32)
    }

    fn draw<DB: DrawingBackend>(&self, root: DrawingArea<DB, Shift>) -> DrawResult {
        root.fill(&WHITE).map_err(e)?;
        let root = root.titled(self.title, (FONT, 22)).map_err(e)?;
        let pairs = self.pairs();
        let panels = root.split_evenly((pairs.len().div_ceil(3).max(1), pairs.len().clamp(1, 3)));
        for (panel, &(kx, ky)) in panels.iter().zip(&pairs) {
            let range = |k: usize| {
                let (lo, hi) = cost_range(self.points, k);
                let pad = (hi - lo) * 0.08;
                (lo - pad)..(hi + pad)
            };
            let mut chart = ChartBuilder::on(panel)
                .margin(14)
                .x_label_area_size(45)
                .y_label_area_size(65)
                .build_cartesian_2d(range(kx), range(ky))
                .map_err(e)?;
            chart
                .configure_mesh()
                .x_desc(self.names[kx])
                .y_desc(self.names[ky])
                .x_label_formatter(&|v| format!("{v:.3}"))
                .y_label_formatter(&|v| format!("{v:.3}"))
                .label_style((FONT, 13))
                .axis_desc_style((FONT, 15))
                .draw()
                .map_err(e)?;
            for p in self.points {
                let xy = (p.cost[kx], p.cost[ky]);
                let colour = if p.rank == 0 { RGBColor(210, 30, 30) } else { RGBColor(120, 120, 140) };
                let style = if p.rank == 0 && !p.supported { colour.stroke_width(2) } else { colour.filled() };
                chart.draw_series(std::iter::once(Circle::new(xy, 6, style))).map_err(e)?;
                if self.points.len() <= 30 || p.rank == 0 {
                    chart
                        .draw_series(std::iter::once(Text::new(p.label.clone(), xy, (FONT, 13).into_font())))
                        .map_err(e)?;
                }
            }
        }
        root.present().map_err(e)?;
        Ok(())
    }
}

/// Parallel coordinates: one polyline per candidate across the costs (front in red).
pub fn parallel_coordinates(title: &str, names: &[&str], points: &[ParetoPoint]) -> Result<Figure, String> {
    render(&Parallel { title, names, points })
}

struct Parallel<'a> {
    title: &'a str,
    names: &'a [&'a str],
    points: &'a [ParetoPoint],
}

impl Drawable for Parallel<'_> {
    fn size(&self) -> (u32, u32) {
        (300 * self.names.len().max(3) as u32, 520)
    }

    fn draw<DB: DrawingBackend>(&self, root: DrawingArea<DB, Shift>) -> DrawResult {
        root.fill(&WHITE).map_err(e)?;
        let root = root.titled(self.title, (FONT, 22)).map_err(e)?;
        // Each axis scaled to [0, 1] over the candidates.
        let k = self.names.len();
        let last = k.saturating_sub(1) as f64;
        let bounds: Vec<(f64, f64)> = (0..k).map(|j| cost_range(self.points, j)).collect();
        let mut chart = ChartBuilder::on(&root)
            .margin(20)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(-0.2f64..last + 0.2, -0.05f64..1.05f64)
            .map_err(e)?;
        chart
            .configure_mesh()
            .disable_x_mesh()
            .x_labels(k)
            .x_label_formatter(&|x| {
                let j = x.round();
                if (x - j).abs() < 1e-6 && (0.0..=last).contains(&j) {
                    self.names[j as usize].to_string()
                } else {
                    String::new()
                }
            })
            .y_desc("cost scaled to the candidates' range (0 best)")
            .label_style((FONT, 14))
            .axis_desc_style((FONT, 15))
            .draw()
            .map_err(e)?;
        let mut order: Vec<&ParetoPoint> = self.points.iter().collect();
        order.sort_by_key(|p| std::cmp::Reverse(p.rank.min(1)));
        for p in order {
            let pts: Vec<(f64, f64)> =
                (0..k).map(|j| (j as f64, (p.cost[j] - bounds[j].0) / (bounds[j].1 - bounds[j].0))).collect();
            let colour = if p.rank == 0 { RGBColor(210, 30, 30) } else { RGBColor(150, 150, 165) };
            chart
                .draw_series(LineSeries::new(pts.clone(), colour.stroke_width(if p.rank == 0 { 3 } else { 1 })))
                .map_err(e)?;
            if let Some(&last) = pts.last().filter(|_| self.points.len() <= 30 || p.rank == 0) {
                chart
                    .draw_series(std::iter::once(Text::new(
                        p.label.clone(),
                        (last.0 + 0.03, last.1),
                        (FONT, 13).into_font(),
                    )))
                    .map_err(e)?;
            }
        }
        root.present().map_err(e)?;
        Ok(())
    }
}

/// How a candidate is drawn on the object.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MarkClass {
    /// On the Pareto front.
    Front,
    /// Feasible, dominated.
    Feasible,
    /// Rejected by the feasibility filter.
    Infeasible,
}

/// A grasp drawn on the object: grasp point and approach direction (object frame).
pub struct GraspMark {
    /// Grasp point in the object frame (m).
    pub point: [f64; 3],
    /// Approach direction in the object frame.
    pub approach: [f64; 3],
    /// How it is drawn.
    pub class: MarkClass,
}

/// The candidates on the cuboid in three orthographic views (top, front, side),
/// each a dot at the grasp point with a tick back along the approach direction:
/// red on the Pareto front, blue feasible, grey rejected.
pub fn grasps_on_object(title: &str, solid: &crate::model::Solid, marks: &[GraspMark]) -> Result<Figure, String> {
    render(&GraspViews { title, solid, marks })
}

struct GraspViews<'a> {
    title: &'a str,
    solid: &'a crate::model::Solid,
    marks: &'a [GraspMark],
}

/// At most this many of a mesh's triangles are drawn per view (the shipped
/// mug's 292 and bottle's 384 are drawn as they are).
const SILHOUETTE_TRIANGLES: usize = 4000;

/// The object as seen along one axis: filled polygons in the view's
/// coordinates `(kx, ky)` (a rectangle, a disc of 48 sides, or each triangle
/// of a mesh, whose union is its silhouette).
fn silhouette(solid: &crate::model::Solid, kx: usize, ky: usize) -> Vec<Vec<(f64, f64)>> {
    use crate::model::Solid;
    let disc = |r: f64| -> Vec<(f64, f64)> {
        (0..48).map(|k| std::f64::consts::TAU * f64::from(k) / 48.0).map(|a| (r * a.cos(), r * a.sin())).collect()
    };
    let rect = |hx: f64, hy: f64| vec![(-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy)];
    match solid {
        Solid::Box { size } => vec![rect(size[kx] / 2.0, size[ky] / 2.0)],
        Solid::Sphere { radius } => vec![disc(*radius)],
        Solid::Cylinder { radius, length } => {
            if ky == 2 {
                vec![rect(*radius, length / 2.0)]
            } else {
                vec![disc(*radius)]
            }
        }
        Solid::Mesh(m) => {
            // A scan's 200 000 triangles would be 600 000 polygons in the SVG.
            let m = m.simplified(SILHOUETTE_TRIANGLES);
            m.triangles
                .iter()
                .map(|t| t.iter().map(|&i| (m.vertices[i as usize][kx], m.vertices[i as usize][ky])).collect())
                .collect()
        }
    }
}

impl Drawable for GraspViews<'_> {
    fn size(&self) -> (u32, u32) {
        (1500, 560)
    }

    fn draw<DB: DrawingBackend>(&self, root: DrawingArea<DB, Shift>) -> DrawResult {
        root.fill(&WHITE).map_err(e)?;
        let root = root.titled(self.title, (FONT, 22)).map_err(e)?;
        let panels = root.split_evenly((1, 3));
        let (size, centre) = self.solid.bounding_box();
        let h = size / 2.0;
        let lowest = centre.z - h.z;
        let reach = 0.06;
        let views =
            [("top view (from +z)", 0usize, 1usize), ("front view (from −y)", 0, 2), ("side view (from +x)", 1, 2)];
        for (panel, (name, kx, ky)) in panels.iter().zip(views) {
            let half = h[kx].max(h[ky]) + reach;
            let (cx, cy) = (centre[kx], centre[ky]);
            let mut chart = ChartBuilder::on(panel)
                .caption(name, (FONT, 16))
                .margin(12)
                .x_label_area_size(40)
                .y_label_area_size(55)
                .build_cartesian_2d(cx - half..cx + half, cy - half..cy + half)
                .map_err(e)?;
            let axis = ["x (m)", "y (m)", "z (m)"];
            chart
                .configure_mesh()
                .light_line_style(WHITE)
                .x_desc(axis[kx])
                .y_desc(axis[ky])
                .x_label_formatter(&|v| format!("{v:.2}"))
                .y_label_formatter(&|v| format!("{v:.2}"))
                .label_style((FONT, 12))
                .axis_desc_style((FONT, 14))
                .draw()
                .map_err(e)?;
            let shape = silhouette(self.solid, kx, ky);
            let fill = RGBColor(235, 225, 200);
            chart.draw_series(shape.iter().map(|p| Polygon::new(p.clone(), fill.filled()))).map_err(e)?;
            if !matches!(self.solid, crate::model::Solid::Mesh(_)) {
                chart
                    .draw_series(
                        shape.iter().map(|p| PathElement::new([&p[..], &p[..1]].concat(), BLACK.stroke_width(1))),
                    )
                    .map_err(e)?;
            }
            if ky == 2 {
                chart
                    .draw_series(LineSeries::new(
                        [(cx - half, lowest), (cx + half, lowest)],
                        RGBColor(90, 60, 30).stroke_width(3),
                    ))
                    .map_err(e)?;
            }
            let mut order: Vec<&GraspMark> = self.marks.iter().collect();
            order.sort_by_key(|m| match m.class {
                MarkClass::Infeasible => 0,
                MarkClass::Feasible => 1,
                MarkClass::Front => 2,
            });
            for m in order {
                let colour = match m.class {
                    MarkClass::Front => RGBColor(210, 30, 30),
                    MarkClass::Feasible => RGBColor(40, 90, 200),
                    MarkClass::Infeasible => RGBColor(170, 170, 170),
                };
                let p = (m.point[kx], m.point[ky]);
                let tail = (p.0 - 0.04 * m.approach[kx], p.1 - 0.04 * m.approach[ky]);
                chart.draw_series(LineSeries::new([tail, p], colour.stroke_width(1))).map_err(e)?;
                let r = if m.class == MarkClass::Front { 4 } else { 3 };
                chart.draw_series(std::iter::once(Circle::new(p, r, colour.filled()))).map_err(e)?;
            }
        }
        root.present().map_err(e)?;
        Ok(())
    }
}

/// The colour of an objective in every figure.
fn objective_colour(o: Objective) -> RGBColor {
    match o {
        Objective::Tov => RGBColor(0, 150, 0),
        Objective::Tme => RGBColor(20, 60, 220),
        Objective::Tem => RGBColor(210, 30, 30),
        Objective::Grip | Objective::SafeTime => RGBColor(140, 70, 170),
    }
}

/// The colour of an objective named in a report's map (every name there is one's).
fn named_colour(name: &str) -> RGBColor {
    name.parse().map_or(RGBColor(140, 70, 170), objective_colour)
}

/// Probability of being the best grasp, per grasp and objective (grouped bars),
/// and of being on the Pareto front (black ticks).
pub fn p_best(title: &str, report: &crate::pipeline::robust::RobustReport) -> Result<Figure, String> {
    render(&PBest { title, report })
}

struct PBest<'a> {
    title: &'a str,
    report: &'a crate::pipeline::robust::RobustReport,
}

impl Drawable for PBest<'_> {
    fn size(&self) -> (u32, u32) {
        ((300 + 60 * self.report.grasps.len()).clamp(700, 2400) as u32, 520)
    }

    fn draw<DB: DrawingBackend>(&self, root: DrawingArea<DB, Shift>) -> DrawResult {
        root.fill(&WHITE).map_err(e)?;
        let root = root.titled(self.title, (FONT, 22)).map_err(e)?;
        let grasps = &self.report.grasps;
        let names: Vec<String> =
            grasps.first().map(|g| crate::pipeline::robust::in_objective_order(&g.p_best)).unwrap_or_default();
        let n = grasps.len().max(1) as f64;
        let mut chart = ChartBuilder::on(&root)
            .margin(14)
            .x_label_area_size(48)
            .y_label_area_size(70)
            .build_cartesian_2d(-0.5f64..(n - 0.5), 0.0f64..1.02f64)
            .map_err(e)?;
        let labels: Vec<String> = grasps.iter().map(|g| g.grasp.to_string()).collect();
        chart
            .configure_mesh()
            .disable_x_mesh()
            .x_desc("grasp")
            .y_desc("probability over the samples")
            .x_labels(grasps.len().min(40))
            .x_label_formatter(&|x| label_at(&labels, *x))
            .label_style((FONT, 14))
            .axis_desc_style((FONT, 16))
            .draw()
            .map_err(e)?;
        let w = 0.8 / names.len().max(1) as f64;
        for (j, name) in names.iter().enumerate() {
            let colour = named_colour(name);
            let bars = grasps.iter().enumerate().map(|(i, g)| {
                let x0 = i as f64 - 0.4 + j as f64 * w;
                Rectangle::new([(x0, 0.0), (x0 + w * 0.9, g.p_best[name])], colour.filled())
            });
            chart
                .draw_series(bars)
                .map_err(e)?
                .label(format!("best {name}"))
                .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 14, y + 5)], colour.filled()));
        }
        chart
            .draw_series(grasps.iter().enumerate().map(|(i, g)| {
                PathElement::new(
                    vec![(i as f64 - 0.42, g.p_front), (i as f64 + 0.42, g.p_front)],
                    BLACK.stroke_width(2),
                )
            }))
            .map_err(e)?
            .label("on the Pareto front")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK.stroke_width(2)));
        legend_and_present(&mut chart, &root, SeriesLabelPosition::UpperRight, 14)
    }
}

/// Each metric's spread over the samples per grasp: 5-95 % bar, median dot, nominal cross.
pub fn metric_spread(title: &str, report: &crate::pipeline::robust::RobustReport) -> Result<Figure, String> {
    render(&Spread { title, report })
}

struct Spread<'a> {
    title: &'a str,
    report: &'a crate::pipeline::robust::RobustReport,
}

impl Spread<'_> {
    fn names(&self) -> Vec<String> {
        self.report.grasps.first().map(|g| crate::pipeline::robust::in_objective_order(&g.metrics)).unwrap_or_default()
    }
}

impl Drawable for Spread<'_> {
    fn size(&self) -> (u32, u32) {
        ((300 + 40 * self.report.grasps.len()).clamp(700, 2000) as u32, 40 + 300 * self.names().len().max(1) as u32)
    }

    fn draw<DB: DrawingBackend>(&self, root: DrawingArea<DB, Shift>) -> DrawResult {
        root.fill(&WHITE).map_err(e)?;
        let root = root.titled(self.title, (FONT, 22)).map_err(e)?;
        let names = self.names();
        let grasps = &self.report.grasps;
        let n = grasps.len().max(1) as f64;
        let labels: Vec<String> = grasps.iter().map(|g| g.grasp.to_string()).collect();
        for (panel, name) in root.split_evenly((names.len().max(1), 1)).iter().zip(&names) {
            let vals = grasps.iter().flat_map(|g| {
                let m = &g.metrics[name];
                [m.q05, m.q95, g.nominal.get(name).copied().unwrap_or(f64::NAN)]
            });
            let (lo, hi) = vals
                .filter(|x| x.is_finite())
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| (a.min(x), b.max(x)));
            let (lo, hi) = finite_range(lo, hi);
            let pad = (hi - lo) * 0.08;
            let mut chart = ChartBuilder::on(panel)
                .margin(10)
                .x_label_area_size(35)
                .y_label_area_size(80)
                .build_cartesian_2d(-0.5f64..(n - 0.5), (lo - pad)..(hi + pad))
                .map_err(e)?;
            chart
                .configure_mesh()
                .disable_x_mesh()
                .y_desc(format!("H_{}", name.to_uppercase()))
                .x_labels(grasps.len().min(40))
                .x_label_formatter(&|x| label_at(&labels, *x))
                .y_label_formatter(&|y| format!("{y:.3e}"))
                .label_style((FONT, 13))
                .axis_desc_style((FONT, 15))
                .draw()
                .map_err(e)?;
            let colour = named_colour(name);
            for (i, g) in grasps.iter().enumerate() {
                let m = &g.metrics[name];
                let x = i as f64;
                if m.q05.is_finite() && m.q95.is_finite() {
                    chart
                        .draw_series(std::iter::once(PathElement::new(
                            vec![(x, m.q05), (x, m.q95)],
                            colour.stroke_width(4),
                        )))
                        .map_err(e)?;
                    chart.draw_series(std::iter::once(Circle::new((x, m.q50), 5, colour.filled()))).map_err(e)?;
                }
                if let Some(v) = g.nominal.get(name).filter(|v| v.is_finite()) {
                    chart.draw_series(std::iter::once(Cross::new((x, *v), 6, BLACK.stroke_width(2)))).map_err(e)?;
                }
            }
        }
        root.present().map_err(e)?;
        Ok(())
    }
}

/// Along the path (s = t/T): the grasp frame's speed (black) and each grasp's
/// permissible speed `v_max` (coloured by grasp number, viridis), log scale.
pub fn safe_speed(title: &str, grasps: &[usize], runs: &[crate::pipeline::RunResult]) -> Result<Figure, String> {
    render(&SafeSpeed { title, grasps, runs })
}

struct SafeSpeed<'a> {
    title: &'a str,
    grasps: &'a [usize],
    runs: &'a [crate::pipeline::RunResult],
}

impl Drawable for SafeSpeed<'_> {
    fn size(&self) -> (u32, u32) {
        (900, 520)
    }

    fn draw<DB: DrawingBackend>(&self, root: DrawingArea<DB, Shift>) -> DrawResult {
        root.fill(&WHITE).map_err(e)?;
        let root = root.titled(self.title, (FONT, 20)).map_err(e)?;
        let values = self.runs.iter().flat_map(|r| r.waypoints.iter().flat_map(|w| [w.speed, w.v_max]));
        let (lo, hi) = values
            .filter(|x| x.is_finite() && *x > 0.0)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| (a.min(x), b.max(x)));
        let (lo, hi) = finite_range(lo.max(1e-6), hi.max(1e-5));
        let mut chart = ChartBuilder::on(&root)
            .margin(14)
            .x_label_area_size(45)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0f64..1.0f64, (lo * 0.8..hi * 1.25).log_scale())
            .map_err(e)?;
        chart
            .configure_mesh()
            .x_desc("s = t / T")
            .y_desc("m/s")
            .y_label_formatter(&|y| format!("{y:.2e}"))
            .label_style((FONT, 14))
            .axis_desc_style((FONT, 16))
            .draw()
            .map_err(e)?;
        let n = self.grasps.len().max(2) as f64;
        for (i, (g, r)) in self.grasps.iter().zip(self.runs).enumerate() {
            let colour = ViridisRGB::get_color(i as f64 / (n - 1.0));
            let pts: Vec<(f64, f64)> =
                r.waypoints.iter().filter(|w| w.v_max.is_finite()).map(|w| (w.s, w.v_max)).collect();
            chart
                .draw_series(LineSeries::new(pts, colour.stroke_width(2)))
                .map_err(e)?
                .label(format!("v_max grasp {g}"))
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(3)));
        }
        if let Some(r) = self.runs.iter().find(|r| !r.waypoints.is_empty()) {
            let pts: Vec<(f64, f64)> = r.waypoints.iter().filter(|w| w.speed > 0.0).map(|w| (w.s, w.speed)).collect();
            chart
                .draw_series(LineSeries::new(pts, BLACK.stroke_width(3)))
                .map_err(e)?
                .label("speed")
                .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK.stroke_width(3)));
        }
        legend_and_present(&mut chart, &root, SeriesLabelPosition::LowerRight, 12)
    }
}

/// The shortest task duration within the permissible speed per grasp (bars), the task's duration as a line.
pub fn safe_time(
    title: &str,
    grasps: &[usize],
    runs: &[crate::pipeline::RunResult],
    duration: f64,
) -> Result<Figure, String> {
    render(&SafeTime { title, grasps, runs, duration })
}

struct SafeTime<'a> {
    title: &'a str,
    grasps: &'a [usize],
    runs: &'a [crate::pipeline::RunResult],
    duration: f64,
}

impl Drawable for SafeTime<'_> {
    fn size(&self) -> (u32, u32) {
        (900, 480)
    }

    fn draw<DB: DrawingBackend>(&self, root: DrawingArea<DB, Shift>) -> DrawResult {
        root.fill(&WHITE).map_err(e)?;
        let root = root.titled(self.title, (FONT, 20)).map_err(e)?;
        let times: Vec<Option<f64>> = self.runs.iter().map(|r| r.metrics.as_ref().map(|m| m.safe_time)).collect();
        let hi = times.iter().flatten().copied().fold(self.duration, f64::max);
        let n = self.grasps.len().max(1) as f64;
        let labels: Vec<String> = self.grasps.iter().map(usize::to_string).collect();
        let mut chart = ChartBuilder::on(&root)
            .margin(14)
            .x_label_area_size(45)
            .y_label_area_size(70)
            .build_cartesian_2d(-0.5f64..(n - 0.5), 0.0f64..(hi * 1.1).max(1e-9))
            .map_err(e)?;
        chart
            .configure_mesh()
            .disable_x_mesh()
            .x_desc("grasp")
            .y_desc("safe_time (s)")
            .x_labels(self.grasps.len().min(40))
            .x_label_formatter(&|x| label_at(&labels, *x))
            .label_style((FONT, 14))
            .axis_desc_style((FONT, 16))
            .draw()
            .map_err(e)?;
        let colour = RGBColor(210, 120, 20);
        chart
            .draw_series(times.iter().enumerate().filter_map(|(i, t)| {
                t.map(|t| Rectangle::new([(i as f64 - 0.35, 0.0), (i as f64 + 0.35, t)], colour.filled()))
            }))
            .map_err(e)?
            .label("safe_time")
            .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 14, y + 5)], colour.filled()));
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(-0.5, self.duration), (n - 0.5, self.duration)],
                BLACK.stroke_width(2),
            )))
            .map_err(e)?
            .label(format!("task duration {:.2} s", self.duration))
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK.stroke_width(2)));
        legend_and_present(&mut chart, &root, SeriesLabelPosition::UpperRight, 13)
    }
}
