//! The controller FMU's tables (one table for every instance) read back by the importer exactly as the writer wrote them
//! (one test binary per FMU crate: each links its FMU's exported C symbols).

mod common;

use common::md::round_trip;

#[test]
fn the_controller_table_reads_back_as_written() {
    round_trip(&controller_fmi::variables::variables());
}
