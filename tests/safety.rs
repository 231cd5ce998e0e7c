//! Permissible speed near people (issue 16): v_max through the effective mass
//! of a Cartesian gantry (closed-form Λ) against the closed form, v_max
//! decreasing in m_e, the time-scaled path meeting the limit at every waypoint,
//! and the body-region table the code loads equal to the documented one.

mod common;

use common::repo;
use nalgebra::Vector6;
use postgrasp::metrics::safety::{v_max, v_max_over, BodyRegion, REGIONS};
use postgrasp::metrics::waypoint_scalars;
use postgrasp::model::{Chain, ChainOptions, Data, RobotTree};
use postgrasp::pipeline::evaluate_run;
use proptest::prelude::*;

/// Three prismatic joints x, y, z in series carrying point-like masses m1, m2,
/// m3 and a 0.4 kg payload at the tool: M = diag(m1+m2+m3+p, m2+m3+p, m3+p) and
/// J = [I; 0], so along a unit u the effective mass is 1/Σ u_i²/M_ii.
fn gantry() -> Chain {
    let link = |name: &str, m: f64| {
        format!(
            r#"<link name="{name}"><inertial><mass value="{m}"/><inertia ixx="1e-6" iyy="1e-6" izz="1e-6" ixy="0" ixz="0" iyz="0"/></inertial></link>"#
        )
    };
    let joint = |name: &str, parent: &str, child: &str, axis: &str| {
        format!(
            r#"<joint name="{name}" type="prismatic"><parent link="{parent}"/><child link="{child}"/><origin xyz="0.1 0.2 0.3"/><axis xyz="{axis}"/><limit lower="-1" upper="1" effort="100" velocity="1"/></joint>"#
        )
    };
    let urdf = format!(
        r#"<robot name="gantry"><link name="base"/>{}{}{}{}{}{}{}<joint name="tool_joint" type="fixed"><parent link="c3"/><child link="tool"/><origin xyz="0 0 0.05"/></joint></robot>"#,
        link("c1", 3.0),
        link("c2", 2.0),
        link("c3", 1.0),
        r#"<link name="tool"><inertial><mass value="0.4"/><inertia ixx="1e-6" iyy="1e-6" izz="1e-6" ixy="0" ixz="0" iyz="0"/></inertial></link>"#,
        joint("x", "base", "c1", "1 0 0"),
        joint("y", "c1", "c2", "0 1 0"),
        joint("z", "c2", "c3", "0 0 1"),
    );
    let tree = RobotTree::from_urdf_str(&urdf, "gantry").unwrap();
    Chain::new(&tree, "base", "tool", &ChainOptions::default()).unwrap()
}

#[test]
fn v_max_from_a_closed_form_effective_mass() {
    let chain = gantry();
    let mut data = Data::new(&chain);
    let frame = chain.frame_id("tool").unwrap();
    let diag = [6.4, 3.4, 1.4];
    for (u, q) in
        [([1.0, 0.0, 0.0], [0.1, -0.2, 0.3]), ([0.0, 0.0, 1.0], [0.0; 3]), ([1.0, 2.0, 2.0], [0.5, 0.5, -0.5])]
    {
        let n: f64 = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
        let unit = Vector6::new(u[0] / n.sqrt(), u[1] / n.sqrt(), u[2] / n.sqrt(), 0.0, 0.0, 0.0);
        let s = waypoint_scalars(&chain, &mut data, &q, &[0.0; 3], &[0.0; 3], frame, &unit);
        let m_e = 1.0 / (0..3).map(|i| unit[i] * unit[i] / diag[i]).sum::<f64>();
        // No direction (u = 0): a² and m_e are 0, as `tov_a2` and `effective_mass` define them, not 0/0.
        let none = waypoint_scalars(&chain, &mut data, &q, &[0.0; 3], &[0.0; 3], frame, &Vector6::zeros());
        assert_eq!((none.tov_a2, none.effective_mass), (0.0, 0.0));
        assert!((s.effective_mass - m_e).abs() < 1e-9 * m_e, "u {u:?}: {} vs {m_e}", s.effective_mass);
        for r in REGIONS.iter().filter(|r| r.transient) {
            let mu = r.mass * m_e / (r.mass + m_e);
            let want = 2.0 * r.quasi_static_force / (mu * r.spring_n_per_mm * 1000.0).sqrt();
            let got = v_max(s.effective_mass, r.region, 2.0);
            assert!((got - want).abs() < 1e-9 * want, "{}: {got} vs {want}", r.name);
        }
    }
    // A worked number: 6.4 kg against the hand (0.6 kg, 75 N/mm, 2 x 140 N):
    // μ = 0.548571 kg, v = 280 / √(0.548571 · 75000) = 1.3804 m/s.
    assert!((v_max(6.4, BodyRegion::Hand, 2.0) - 1.380_4).abs() < 1e-4);
    assert_eq!(v_max(0.0, BodyRegion::Chest, 2.0), f64::INFINITY);
}

proptest! {
    /// More effective mass, less permissible speed, for every region, and the
    /// minimum over regions is one of them.
    #[test]
    fn v_max_decreases_with_effective_mass(m in 0.01f64..500.0, dm in 0.001f64..100.0, factor in 0.5f64..3.0) {
        for r in REGIONS.iter().filter(|r| r.transient) {
            prop_assert!(v_max(m + dm, r.region, factor) < v_max(m, r.region, factor));
        }
        let all: Vec<BodyRegion> = REGIONS.iter().filter(|r| r.transient).map(|r| r.region).collect();
        let min = v_max_over(m, &all, factor);
        prop_assert!(all.iter().any(|&r| v_max(m, r, factor) == min));
    }
}

/// Slowing the task to its safe_time (durations × c, the sample rate / c so the
/// waypoints fall at the same s) keeps speed ≤ v_max at every waypoint and
/// touches the limit somewhere.
#[test]
fn the_task_slowed_to_its_safe_time_meets_every_limit() {
    let setup = common::paper_setup(None);
    for (t, g) in [(0usize, 4usize), (1, 0), (2, 9)] {
        let task = &common::paper_tasks()[t];
        let r = evaluate_run(&setup, task, &setup.scene.grasps[g]).unwrap();
        let safe = r.metrics.as_ref().unwrap().safe_time;
        let c = safe / task.duration();
        // Checked before the slowed run is made: with an infinite safe time (a v_max of 0) that
        // run would have infinitely many waypoints, and the test would hang instead of failing.
        assert!(c > 0.0 && c.is_finite(), "task {} grasp {}: safe time {safe} s", t + 1, g + 1);
        let mut slow = task.clone();
        slow.sample_rate /= c;
        for s in &mut slow.segments {
            s.duration *= c;
        }
        let r2 = evaluate_run(&setup, &slow, &setup.scene.grasps[g]).unwrap();
        assert_eq!(r2.waypoints.len(), r.waypoints.len());
        let worst = r2.waypoints.iter().filter(|w| w.v_max.is_finite()).map(|w| w.speed / w.v_max).fold(0.0, f64::max);
        // The slower run's redundancy resolution drifts a little differently (its
        // null-space pull acts over a longer time), so m_e, and v_max, move by a little.
        eprintln!("task {} grasp {}: worst speed / v_max {worst}", t + 1, g + 1);
        assert!(worst <= 1.0 + 1e-2, "task {} grasp {}: speed / v_max = {worst}", t + 1, g + 1);
        assert!(worst >= 1.0 - 1e-2, "task {} grasp {}: the limit is touched: {worst}", t + 1, g + 1);
        let m2 = r2.metrics.unwrap();
        assert!(
            (m2.safe_time - slow.duration()).abs() <= 1e-2 * slow.duration(),
            "{} vs {}",
            m2.safe_time,
            slow.duration()
        );
    }
}

/// The table docs/safety.md documents is the one the code loads.
#[test]
fn the_documented_table_is_the_loaded_one() {
    let doc = std::fs::read_to_string(repo("docs/safety.md")).unwrap();
    let rows: Vec<Vec<String>> = doc
        .lines()
        .filter(|l| l.starts_with("| `"))
        .map(|l| l.trim_matches('|').split('|').map(|c| c.trim().trim_matches('`').to_string()).collect())
        .collect();
    assert_eq!(rows.len(), REGIONS.len(), "{rows:?}");
    for (row, r) in rows.iter().zip(&REGIONS) {
        assert_eq!(row[0], r.name);
        assert_eq!(row[2].parse::<f64>().unwrap(), r.quasi_static_force, "{}", r.name);
        assert_eq!(row[3].parse::<f64>().unwrap(), r.spring_n_per_mm, "{}", r.name);
        assert_eq!(row[4].parse::<f64>().unwrap(), r.mass, "{}", r.name);
        assert_eq!(row[5] == "yes", r.transient, "{}", r.name);
    }
    let scene = postgrasp::planning::Scene::from_toml(
        &std::fs::read_to_string(repo("scenes/paper.toml"))
            .unwrap()
            .replace("[grasp_space]", "[safety]\nregions = [\"skull\"]\n\n[grasp_space]"),
        "skull.toml",
        Some(repo("scenes")),
    );
    let err = scene.unwrap_err().to_string();
    assert!(
        err.contains("skull.toml") && err.contains("safety.regions") && err.contains("no transient contact"),
        "{err}"
    );
}

/// Every body region's scene name reads back as that region (and its limits);
/// an unknown name is an error listing the names.
#[test]
fn body_region_names_parse() {
    for r in &REGIONS {
        let parsed: BodyRegion = r.name.parse().unwrap();
        assert_eq!(parsed, r.region, "{}", r.name);
        assert_eq!(parsed.limits().name, r.name);
    }
    assert_eq!("hand".parse::<BodyRegion>(), Ok(BodyRegion::Hand));
    assert_eq!("chest".parse::<BodyRegion>(), Ok(BodyRegion::Chest));
    let e = "elbow joint".parse::<BodyRegion>().unwrap_err();
    assert!(e.contains("'elbow joint'") && e.contains("skull") && e.contains("hand"), "{e}");
}
