//! The postural-stability and load models of the seed report, derived as
//! `MODELS.md` describes.

pub mod cart;
pub mod coupled;
pub mod graham;
pub mod legacy;
pub mod link;
pub mod pendulum;
pub mod pendulum_batch;
pub mod pendulum_linear;
pub mod slung;
pub mod stepper;
