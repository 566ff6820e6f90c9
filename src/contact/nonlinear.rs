//! Nonlinear time integration to a steady cycle (MODEL.md §2.4). Work in progress.
