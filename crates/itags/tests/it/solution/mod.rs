//! The verifier.

mod verify;
mod verify_maps;
