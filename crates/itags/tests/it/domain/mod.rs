//! Problem and map generators.

mod domains;
mod maps;
mod mrta_domain;
mod robocup_generate;
