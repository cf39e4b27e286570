//! Problem generators and, later, map importers.

pub mod maps;
pub mod random;
