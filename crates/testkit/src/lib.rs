//! `ashlight-testkit`: what tests — ashlight's own and its users' — need and an embedder
//! does not, so that building `ashlight` compiles neither nv-flip (a C++ library) nor a TOML
//! parser.
//!
//! - [`suite`]: golden-image render tests — a TOML manifest, FLIP comparison with per-test
//!   thresholds, blessing, reports (`ashlight test`, the repository's `render_suite` test).
//! - [`test_host`]: a host application in miniature — its own instance, device, images and
//!   command buffers — for tests of embedding.
#![deny(missing_docs)]

pub mod suite;
pub mod test_host;
