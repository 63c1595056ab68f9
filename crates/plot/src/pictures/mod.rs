//! One module per still picture, each drawn with the toolkit in `draw`.

pub(crate) mod figure3;
pub(crate) mod gait;
pub(crate) mod joints;
pub(crate) mod paths;
pub(crate) mod stability;
pub(crate) mod torque_speed;
pub(crate) mod workspace;
