//! Problem generators and, later, map importers.

pub mod random;
