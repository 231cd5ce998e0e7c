//! The embedded default inputs: the paper's scene, its three tasks and the
//! project's Baxter URDF, compiled into the binary so that `postgrasp sweep`
//! runs from any directory.

pub const PAPER_SCENE: &str = include_str!("../scenes/paper.toml");
pub const PAPER_SCENE_SOURCE: &str = "<embedded scenes/paper.toml>";
pub const BAXTER_URDF: &str = include_str!("../urdf/baxter.urdf");
pub const BAXTER_URDF_SOURCE: &str = "<embedded urdf/baxter.urdf>";
pub const PAPER_TASKS: [(&str, &str); 3] = [
    ("task1", include_str!("../tasks/task1.toml")),
    ("task2", include_str!("../tasks/task2.toml")),
    ("task3", include_str!("../tasks/task3.toml")),
];
