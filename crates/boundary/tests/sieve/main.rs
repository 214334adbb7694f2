//! Sieve transfer rates (Chapters 5–6) against their defining integrals.

mod agreement;
mod binary;
mod errata;
mod first_order;
mod first_order_errata;
mod monosized;
mod props;
