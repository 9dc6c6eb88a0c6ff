"""Where every file comes from: the append-only event log and the step that writes it (step), committed
results checked against the hashes their logs give (committed), the audits of a local log and of a
committed campaign, single-precision copies of averages, the RO-Crate of a log."""
