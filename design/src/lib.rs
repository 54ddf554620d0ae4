//! Control design from identified models, as pure math (no FMI, no files): polynomials in
//! `q^-1` ([`poly`]), the Diophantine equation by its Sylvester matrix ([`diophantine`]),
//! design targets and their z-plane poles ([`targets`]), RST pole assignment with integral
//! action ([`placement`]), robustness on the unit circle ([`robust`]), the low region's PI,
//! its feed-forward from the static map and the gain schedule ([`low`], [`static_map`]), and
//! the whole controller's design with its report ([`controller`]).
//!
//! Models are `A(q^-1) y(t) = q^-nk B(q^-1) u(t) (+ C(q^-1) e(t))` with `A = 1 + a1 q^-1 + ...`,
//! `B = b1 + b2 q^-1 + ...` (so `nk = 1`: `b1` multiplies `u(t-1)`), in the controller's units.

pub mod controller;
pub mod diophantine;
pub mod low;
pub mod placement;
pub mod poly;
pub mod robust;
pub mod static_map;
pub mod targets;
