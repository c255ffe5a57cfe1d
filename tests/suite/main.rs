//! The integration tests: one binary (one link of the library), one module per stage or topic,
//! each testing through the public API only. `cargo test --test suite <module>::` runs one module.

mod alignment;
mod c_header;
mod common;
mod dithering;
mod export;
mod field;
mod mapping;
mod mesh_io;
mod metric;
mod pattern_graph;
mod pipeline;
mod quadrangulation;
mod toolpath;
mod tour;
mod triangulation_corpus;
