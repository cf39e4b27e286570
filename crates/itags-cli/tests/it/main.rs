//! The command line's integration tests, one binary; a module per area,
//! fixtures in `common`.

mod common;

mod cli;
mod generate;
mod import;
mod robust;
mod ros;
mod shards;
