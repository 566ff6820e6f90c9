//! Whole-body vibration comfort (ISO 2631-1, ISO 7096). Work in progress.

pub mod objective;
