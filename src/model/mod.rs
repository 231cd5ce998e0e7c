//! Robot models: URDF parsing into a validated tree (`urdf`), the serial
//! chain the algorithms run on (`chain`) and the buffers they write into
//! (`data`); the shapes of rigid objects ([`Solid`]) and the closed triangle
//! meshes some are ([`TriMesh`], read from OBJ and STL files); the table and
//! the object around the robot ([`Table`], [`ObjectSpec`]: one geometry that
//! the scene reader, the engine and the recordings take); what a
//! recording draws of the robot ([`RobotVisuals`]: its visual meshes found and read).

pub(crate) mod chain;
pub(crate) mod data;
pub(crate) mod mesh;
pub(crate) mod scenery;
pub(crate) mod solid;
pub(crate) mod urdf;
pub(crate) mod visual;

pub use chain::{
    gravity_if, quaternion_w_positive, Body, Chain, ChainOptions, Frame, LimitKind, Payload, STANDARD_GRAVITY,
};
pub use data::Data;
pub use mesh::{TriMesh, MAX_TRIANGLES};
pub use scenery::{ObjectSpec, Table};
pub use solid::Solid;
pub use urdf::{Geometry, Joint, JointKind, JointLimit, Link, RobotTree, Shape, TreeStep};
pub use visual::{resolve_mesh, LinkDrawing, MissingMesh, Part, RobotVisuals};
