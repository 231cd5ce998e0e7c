//! The grasp frame's path during the post-grasp motion, by the paper's eq. (GT):
//! `X_base_grasp(t) = X_base_obj(t) · X_obj_grasp`.
//!
//! The direction of motion `u` of the metrics (TOV, effective mass) is the
//! path's tangent as a twist at the grasp frame's origin, `[v; ω]` (base axes),
//! scaled to unit length in the norm `√(|v|² + L²|ω|²)`: a turn of 1 rad counts
//! as a move of `L` metres (the task's `turn_length`, default the object's
//! radius of gyration about its CoM, `√(tr I / 2m)`). With no turn it is the
//! unit path tangent `[d/|d|; 0]` of the paper; at a pure turn about the grasp
//! point it is `[0; axis/L]`, so `1/(uᵀΛ⁻¹u)` is the rotational effective
//! inertia over `L²` (kg) and `a²` the rotational manipulability times `L²`.
//! Where the object is at rest the tangent is still defined (see
//! [`crate::planning::task::ObjectState::tangent`]).

use nalgebra::{Translation3, Vector3, Vector6};

use crate::kinematics::ik::{PathPoint, PathTarget};
use crate::model::ObjectSpec;
use crate::planning::path_file::REST_FRACTION;
use crate::planning::task::{stack, Task};
use crate::spatial::Pose;

/// The grasp-frame path of one (task, grasp) pair, evaluable at any time.
#[derive(Clone, Debug)]
pub struct GraspPath<'a> {
    /// The task.
    pub task: &'a Task,
    /// Object pose at the start of the task, `X_base_obj(0)`.
    pub base_from_object0: Pose,
    /// The grasp, `X_obj_grasp`.
    pub object_from_grasp: Pose,
    /// `L` of the direction's norm (m).
    pub turn_length: f64,
    /// A path task's peak of `√(|v|² + L²|ω|²)` per phase (the null-space weight's scale).
    phase_peak: Vec<f64>,
}

/// The path at one time.
#[derive(Clone, Debug, PartialEq)]
pub struct Waypoint {
    /// Time since the task started (s).
    pub t: f64,
    /// Path parameter `s = t / T`.
    pub s: f64,
    /// Index of the task's phase (segment) `t` falls in.
    pub segment: usize,
    /// The object's CoM frame.
    pub base_from_object: Pose,
    /// The grasp frame.
    pub base_from_grasp: Pose,
    /// Grasp-frame twist `[ṗ; ω]`, base axes (LOCAL_WORLD_ALIGNED), m/s and rad/s.
    pub twist: Vector6<f64>,
    /// Its time derivative `[p̈; ω̇]`.
    pub accel: Vector6<f64>,
    /// The object's (CoM's) twist `[v; ω]`, base axes.
    pub object_twist: Vector6<f64>,
    /// Its time derivative `[a; α]`.
    pub object_accel: Vector6<f64>,
    /// Direction of motion `u` (module docs): unit in `√(|v|² + L²|ω|²)`.
    pub direction: Vector6<f64>,
}

fn lin(x: &Vector6<f64>) -> Vector3<f64> {
    x.fixed_rows::<3>(0).into_owned()
}

fn ang(x: &Vector6<f64>) -> Vector3<f64> {
    x.fixed_rows::<3>(3).into_owned()
}

/// A path file's phase whose peak speed is below this fraction of the path's
/// largest is a hold: its null-space weight is its speed over that fraction of
/// the largest peak, not over its own peak.
pub const HOLD_FRACTION: f64 = 0.1;

/// `√(|v|² + L²|ω|²)` of a twist.
#[must_use]
pub fn weighted_norm(x: &Vector6<f64>, turn_length: f64) -> f64 {
    (lin(x).norm_squared() + turn_length * turn_length * ang(x).norm_squared()).sqrt()
}

impl<'a> GraspPath<'a> {
    /// The path of grasp `object_from_grasp` on `object` (its pose at the start,
    /// its radius of gyration for the default turn length) along `task`.
    #[must_use]
    pub fn new(task: &'a Task, object: &ObjectSpec, object_from_grasp: Pose) -> GraspPath<'a> {
        let turn_length = task.turn_length.unwrap_or_else(|| object.radius_of_gyration());
        let phase_peak = task.path.as_ref().map_or_else(Vec::new, |p| {
            let mut peak = vec![0.0f64; p.phase_names.len()];
            for (tw, &ph) in p.row_twist.iter().zip(&p.row_phase) {
                peak[ph] = peak[ph].max(weighted_norm(tw, turn_length));
            }
            // Phases that meet in motion share their largest peak, so the weight is
            // continuous where one phase runs into the next (a jump would be a jump
            // of the null-space velocity); they are scaled apart only where the
            // object rests between them, as segments always do.
            let mut group = peak.clone();
            let mut first = 0;
            for i in 1..=peak.len() {
                let joined = i < peak.len() && {
                    let speed = weighted_norm(&p.state_twist(p.phase_starts[i]), turn_length);
                    speed >= REST_FRACTION * peak[i - 1].min(peak[i])
                };
                if !joined {
                    let top = group[first..i].iter().copied().fold(0.0, f64::max);
                    group[first..i].iter_mut().for_each(|g| *g = top);
                    first = i;
                }
            }
            // A phase that hardly moves (a hold, whose peak is the data's noise) is
            // scaled by the path's peak: its weight stays small instead of swinging 0..1.
            let top = group.iter().copied().fold(0.0, f64::max);
            group.iter().map(|&p| p.max(HOLD_FRACTION * top)).collect()
        });
        GraspPath { task, base_from_object0: object.base_from_object, object_from_grasp, turn_length, phase_peak }
    }

    /// The path at time `t` (clamped to `[0, T]`): the grasp frame moves with
    /// the object, `v_g = v + ω × r`, `a_g = a + α × r + ω × (ω × r)` with `r`
    /// from the CoM to the grasp frame's origin.
    #[must_use]
    pub fn at(&self, t: f64) -> Waypoint {
        let total = self.task.duration();
        let t = t.clamp(0.0, total);
        let st = self.task.state(t, &self.base_from_object0);
        let base_from_grasp = st.pose * self.object_from_grasp;
        let r = base_from_grasp.translation.vector - st.pose.translation.vector;
        let (v, w) = (lin(&st.twist), ang(&st.twist));
        let (a, alpha) = (lin(&st.accel), ang(&st.accel));
        let tw = ang(&st.tangent);
        let tangent = stack(&(lin(&st.tangent) + tw.cross(&r)), &tw);
        let norm = weighted_norm(&tangent, self.turn_length);
        Waypoint {
            t,
            s: t / total,
            segment: st.phase,
            base_from_object: st.pose,
            base_from_grasp,
            twist: stack(&(v + w.cross(&r)), &w),
            accel: stack(&(a + alpha.cross(&r) + w.cross(&w.cross(&r))), &alpha),
            object_twist: st.twist,
            object_accel: st.accel,
            direction: if norm > 0.0 { tangent / norm } else { tangent },
        }
    }

    /// The IK's null-space weight `ṡ/ṡ_max` and its time derivative: of the
    /// segment's time law; for a path file, the object's speed
    /// `√(|v|² + L²|ω|²)` over its phase's peak (which equals `ṡ/ṡ_max` on a
    /// straight segment). Phases that meet in motion (speed at their boundary at
    /// least [`REST_FRACTION`] of their peaks) share the larger peak, so the
    /// weight is continuous; a hold's peak is at least `HOLD_FRACTION` of the path's.
    #[must_use]
    pub fn speed_profile(&self, t: f64) -> (f64, f64) {
        let Some(p) = &self.task.path else {
            return self.task.segment_speed_profile(t);
        };
        // The object's twist and its rate only: no pose, no direction (this runs at every IK step).
        let t = t.clamp(0.0, p.duration());
        let st = p.state(t);
        let peak = self.phase_peak[p.phase_at(t)];
        let l2 = self.turn_length * self.turn_length;
        let speed = (st.velocity.norm_squared() + l2 * st.angular_velocity.norm_squared()).sqrt();
        if peak <= 0.0 || speed <= 0.0 {
            return (0.0, 0.0);
        }
        let rate = (st.velocity.dot(&st.acceleration) + l2 * st.angular_velocity.dot(&st.angular_acceleration)) / speed;
        (speed / peak, rate / peak)
    }

    /// Number of waypoint intervals: `ceil(T · rate)`.
    #[must_use]
    pub fn intervals(&self) -> usize {
        ((self.task.duration() * self.task.sample_rate) - 1e-9).ceil().max(1.0) as usize
    }

    /// Uniform samples `t_k = k·T/N`, k = 0..=N.
    #[must_use]
    pub fn waypoints(&self) -> Vec<Waypoint> {
        let n = self.intervals();
        let total = self.task.duration();
        (0..=n).map(|k| self.at(total * k as f64 / n as f64)).collect()
    }
}

/// A straight-line motion of the tool frame between two poses of equal
/// orientation (the descent to the grasp, the retreat after release), with a
/// time law over `duration`.
#[derive(Clone, Debug)]
pub struct LinePath {
    /// Start pose.
    pub from: Pose,
    /// End pose.
    pub to: Pose,
    /// Duration (s).
    pub duration: f64,
    /// Time law.
    pub time_law: crate::planning::TimeLaw,
}

impl LinePath {
    /// Pose, twist `[ṗ; 0]` and its derivative at time t (clamped).
    #[must_use]
    pub fn at(&self, t: f64) -> PathPoint {
        let (s, ds, dds) = self.time_law.eval(t.clamp(0.0, self.duration), self.duration);
        let d = self.to.translation.vector - self.from.translation.vector;
        PathPoint {
            pose: Translation3::from(d * s) * self.from,
            twist: Vector6::new(d.x * ds, d.y * ds, d.z * ds, 0.0, 0.0, 0.0),
            accel: Vector6::new(d.x * dds, d.y * dds, d.z * dds, 0.0, 0.0, 0.0),
        }
    }

    /// `ṡ/ṡ_max` and its time derivative.
    #[must_use]
    pub fn speed_profile(&self, t: f64) -> (f64, f64) {
        speed_profile(self.time_law, t, self.duration)
    }

    /// `k = 0..=N` samples at about `rate` per second.
    #[must_use]
    pub fn times(&self, rate: f64) -> Vec<f64> {
        sample_times(self.duration, rate)
    }
}

/// Uniform times over `[0, duration]`, `ceil(duration · rate)` intervals.
#[must_use]
pub fn sample_times(duration: f64, rate: f64) -> Vec<f64> {
    let n = ((duration * rate) - 1e-9).ceil().max(1.0) as usize;
    (0..=n).map(|k| duration * k as f64 / n as f64).collect()
}

/// `(ṡ/ṡ_max, s̈/ṡ_max)` of a time law at time t of a segment: 0 at both ends,
/// 1 at mid-segment.
#[must_use]
pub fn speed_profile(law: crate::planning::TimeLaw, t: f64, duration: f64) -> (f64, f64) {
    let (_, ds, dds) = law.eval(t, duration);
    let (_, peak, _) = law.eval(duration / 2.0, duration);
    (ds / peak, dds / peak)
}

impl PathTarget for LinePath {
    fn target(&self, t: f64) -> PathPoint {
        self.at(t)
    }
    fn null_space_weight(&self, t: f64) -> (f64, f64) {
        self.speed_profile(t)
    }
}

impl PathTarget for GraspPath<'_> {
    fn target(&self, t: f64) -> PathPoint {
        let w = self.at(t);
        PathPoint { pose: w.base_from_grasp, twist: w.twist, accel: w.accel }
    }
    fn null_space_weight(&self, t: f64) -> (f64, f64) {
        self.speed_profile(t)
    }
}
