//! The memory limit of a query, fitted to the machine.
//!
//! A query's term store is bounded by [`crate::Options::max_cells`]; past
//! it the query ends with E0906 instead of the process aborting on a
//! failed allocation. A process that may use `B` bytes gets a quarter of
//! them as cells ([`cells_for`]): the heap's vector may hold twice its
//! length while it grows, and the machine's other stacks, the bags of
//! `findall/3` and the program need room too. `B` is the smallest of the
//! address-space limit (`ulimit -v`), the cgroup's memory limit and the
//! physical memory ([`fitted_max_cells`], from the texts of
//! `/proc/self/limits`, `/sys/fs/cgroup/memory.max` and `/proc/meminfo`,
//! which the caller reads: the engine does no IO). Without them,
//! [`Options::default`](crate::Options) assumes [`FALLBACK_BYTES`].

/// Bytes of one term cell.
pub const CELL_BYTES: usize = 16;
/// The largest limit: 128 Mi cells (2 GiB of live terms). Heap addresses
/// are 32-bit, so no limit may pass `u32::MAX` cells either.
pub const MAX_CELLS: usize = 128 << 20;
/// The memory assumed when the machine's is not known: 2 GiB, which gives
/// 32 Mi cells (512 MiB of terms) and fits a 2 GB `ulimit -v`.
pub const FALLBACK_BYTES: u64 = 2 << 30;

/// The cell limit of [`crate::Options::default`].
pub fn default_max_cells() -> usize {
    cells_for(FALLBACK_BYTES)
}

/// The cell limit for a process that may use `bytes` in all.
pub fn cells_for(bytes: u64) -> usize {
    let cells = bytes / 4 / CELL_BYTES as u64;
    (cells as usize).clamp(1 << 16, MAX_CELLS)
}

/// The cell limit for this machine, from the texts of
/// `/proc/self/limits`, `/sys/fs/cgroup/memory.max` and `/proc/meminfo`
/// (each `None` when it cannot be read): [`cells_for`] the smallest limit
/// they give, or [`FALLBACK_BYTES`] when they give none.
pub fn fitted_max_cells(
    limits: Option<&str>,
    cgroup: Option<&str>,
    meminfo: Option<&str>,
) -> usize {
    let bytes = [
        limits.and_then(address_space_limit),
        cgroup.and_then(|t| t.trim().parse::<u64>().ok()),
        meminfo.and_then(mem_total),
    ]
    .into_iter()
    .flatten()
    .min()
    .unwrap_or(FALLBACK_BYTES);
    cells_for(bytes)
}

/// The soft `Max address space` of `/proc/self/limits`, `None` when
/// unlimited.
pub fn address_space_limit(limits: &str) -> Option<u64> {
    let line = limits
        .lines()
        .find(|l| l.starts_with("Max address space"))?;
    line["Max address space".len()..]
        .split_whitespace()
        .next()?
        .parse()
        .ok()
}

/// `MemTotal` of `/proc/meminfo`, in bytes.
pub fn mem_total(meminfo: &str) -> Option<u64> {
    let line = meminfo.lines().find(|l| l.starts_with("MemTotal:"))?;
    let kib: u64 = line["MemTotal:".len()..]
        .split_whitespace()
        .next()?
        .parse()
        .ok()?;
    Some(kib * 1024)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn limits_are_read_from_proc_text() {
        let limits = "Limit                     Soft Limit           Hard Limit           Units\n\
                      Max cpu time              unlimited            unlimited            seconds\n\
                      Max address space         2048000000           unlimited            bytes\n";
        assert_eq!(address_space_limit(limits), Some(2_048_000_000));
        let unlimited =
            "Max address space         unlimited            unlimited            bytes\n";
        assert_eq!(address_space_limit(unlimited), None);
        assert_eq!(
            mem_total("MemTotal:       24684544 kB\nMemFree: 1 kB\n"),
            Some(24_684_544 * 1024)
        );
    }

    #[test]
    fn a_2gb_address_space_gives_a_limit_well_inside_it() {
        // `ulimit -v 2000000` (KiB): the heap may take at most a quarter,
        // so that doubling its vector still fits
        let cells = cells_for(2_000_000 * 1024);
        assert!(cells * CELL_BYTES * 2 <= 2_000_000 * 1024 / 2);
        assert!(cells >= 1 << 20);
        assert_eq!(cells_for(u64::MAX), MAX_CELLS);
    }

    #[test]
    fn the_smallest_limit_wins() {
        let limits = "Max address space         2048000000           unlimited            bytes\n";
        let meminfo = "MemTotal:       24684544 kB\n";
        assert_eq!(
            fitted_max_cells(Some(limits), Some("max\n"), Some(meminfo)),
            cells_for(2_048_000_000)
        );
        assert_eq!(
            fitted_max_cells(None, Some("1073741824\n"), Some(meminfo)),
            cells_for(1 << 30)
        );
        assert_eq!(fitted_max_cells(None, None, None), default_max_cells());
    }
}
