//! Problem generators and map generators.

pub mod icra2021;
pub mod maps;
pub mod random;
