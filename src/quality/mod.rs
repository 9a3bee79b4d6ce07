//! Speed/accuracy measurement: image metrics (FLIP, RMSE, shadow-state mismatch), the quality
//! knobs and their sweeps against the CPU reference renderer (`crate::reference`), the report
//! (CSV, Markdown, Pareto front) and plots, for `voxen bench quality`.
#![deny(unsafe_code)]
pub mod first_hit;
pub mod knobs;
pub mod metrics;
pub mod plot;
pub mod report;
pub mod sweep;
pub mod terrain_lod;
pub mod extremes;
pub mod voxel_set;
