include(Catch)
add_executable(flatchute_tests
  unit/main.cpp
  unit/test_contact_law.cpp
  unit/test_collisions.cpp
  unit/test_incline.cpp
  unit/test_energy.cpp
  unit/test_neighbors.cpp
  unit/test_contact_history.cpp
  unit/test_config.cpp
  unit/test_io.cpp
  unit/test_determinism.cpp
  unit/test_team.cpp
  unit/test_analysis.cpp
  unit/test_bond_order.cpp
  unit/test_fits.cpp
  unit/test_bench_tools.cpp
  unit/test_lammps_variant.cpp
  unit/test_reliability.cpp
  regression/test_channel_flow.cpp
  regression/test_regimes.cpp)
target_include_directories(flatchute_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/pipeline/bench)
target_link_libraries(flatchute_tests PRIVATE flatchute_sim flatchute_analysis Catch2::Catch2)
target_compile_definitions(flatchute_tests PRIVATE FLATCHUTE_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                           FLATCHUTE_SIM_BINARY="$<TARGET_FILE:flatchute-sim>")
add_dependencies(flatchute_tests flatchute-sim flatchute-export)
catch_discover_tests(flatchute_tests WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
# CTest splits a discovered name at ';', and the halves match no test case: such a case would never
# run while CTest reports it passed.
file(GLOB flatchute_test_sources ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/regression/*.cpp)
foreach(source ${flatchute_test_sources})
  file(STRINGS ${source} named_with_semicolon REGEX "TEST_CASE\\(\"[^\"]*;")
  if(named_with_semicolon)
    message(FATAL_ERROR "${source}: a TEST_CASE name holds ';', which CTest cannot run: ${named_with_semicolon}")
  endif()
endforeach()

# The pipeline end to end (smoke preset), its audit and the published-number check.
add_test(NAME pipeline_smoke_end_to_end COMMAND ${CMAKE_SOURCE_DIR}/tests/pipeline/smoke.sh ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(pipeline_smoke_end_to_end PROPERTIES TIMEOUT 1200 RUN_SERIAL FALSE)

# The committed LAMMPS dumps of the two-body test are LAMMPS's own: regenerated and compared when lmp is
# installed (`make compare-lammps` and `make bench` install it), skipped otherwise.
add_test(NAME lammps_reference_dumps COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/lammps/make_reference.py --check --build ${CMAKE_BINARY_DIR})
set_tests_properties(lammps_reference_dumps PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
# LAMMPS's grains as flatchute snapshots, through a restart and back (compare_lammps.py maps).
add_test(NAME lammps_restart_as_snapshot COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/lammps/restart_snapshot_check.py ${CMAKE_BINARY_DIR})
set_tests_properties(lammps_restart_as_snapshot PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
# A failed write, huge and binary grain files, inputs the engine cannot simulate: a message and a non-zero exit.
add_test(NAME simulator_faults_end_in_messages COMMAND ${CMAKE_SOURCE_DIR}/tests/pipeline/faults.sh ${CMAKE_BINARY_DIR})
set_tests_properties(simulator_faults_end_in_messages PROPERTIES TIMEOUT 300)
add_test(NAME simulator_stops_on_sigterm COMMAND ${CMAKE_SOURCE_DIR}/tests/pipeline/signals.sh ${CMAKE_BINARY_DIR})
set_tests_properties(simulator_stops_on_sigterm PROPERTIES TIMEOUT 300)
# make audit on a committed campaign: traced, its derived files made again, an edited copy caught.
add_test(NAME audit_of_committed_campaign COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/pipeline/audit_committed_check.py ${CMAKE_BINARY_DIR})
set_tests_properties(audit_of_committed_campaign PROPERTIES TIMEOUT 600)
# Its replays: one stopped by SIGTERM resumed from its checkpoint (--keep); one recorded settles a dirty-tree run.
add_test(NAME audit_replay_kept_and_recorded COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/pipeline/audit_replay_check.py ${CMAKE_BINARY_DIR})
# The engine built for baseline x86-64 gives the default (AVX2/AVX-512) build's bytes.
add_test(NAME isa_does_not_change_results COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/pipeline/isa_check.py ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(isa_does_not_change_results PROPERTIES TIMEOUT 900)
# A stop while a settled start is settling: prompt, exit 0, nothing written.
add_test(NAME stop_while_settling COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/pipeline/settling_stop_check.py ${CMAKE_BINARY_DIR})
set_tests_properties(stop_while_settling PROPERTIES TIMEOUT 300)
# The exported trajectories opened by LAMMPS (read_dump, rerun) and ASE, each when installed.
add_test(NAME clients_open_exports COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/pipeline/clients_check.py ${CMAKE_BINARY_DIR})
set_tests_properties(clients_open_exports PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS clients)
# The XDMF sidecar opened by ParaView (pvbatch under xvfb-run), with its default and its legacy reader.
add_test(NAME paraview_opens_xdmf COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/pipeline/paraview_check.py ${CMAKE_BINARY_DIR})
set_tests_properties(paraview_opens_xdmf PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS clients)
# The RO-Crate expanded by a JSON-LD processor (pyld) offline: no property dropped.
add_test(NAME crate_expands_as_json_ld COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/pipeline/crate_jsonld_check.py ${CMAKE_BINARY_DIR})
set_tests_properties(crate_expands_as_json_ld PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120 LABELS clients)
# Trajectories, HDF5 and CSV files read by other programs' readers (h5py, numpy, pandas).
add_test(NAME files_open_in_other_tools COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/pipeline/interchange_check.py ${CMAKE_BINARY_DIR})
set_tests_properties(files_open_in_other_tools PROPERTIES TIMEOUT 300)
# The campaign on a one-node Slurm cluster started by the test (installs slurm-wlm and munge).
add_test(NAME campaign_on_slurm COMMAND ${CMAKE_SOURCE_DIR}/tests/pipeline/slurm.sh ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(campaign_on_slurm PROPERTIES TIMEOUT 900)
# A campaign stopped part-way, committed, continued elsewhere from the commit, and committed again.
add_test(NAME campaign_commit_and_resume COMMAND ${CMAKE_SOURCE_DIR}/tests/pipeline/campaign_commit.sh ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(campaign_commit_and_resume PROPERTIES TIMEOUT 900)
# No committed file over 2 MiB: a table gzipped, byte-identical on a rerun, read back as the table
# (campaign.py, common.py); averages still over it in single precision left out with a note.
add_test(NAME large_files_within_commit_limit COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/pipeline/large_files_check.py)
# campaign-status's "at rest since t" against where a real run of a settling pile stops.
add_test(NAME campaign_status_at_rest COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/pipeline/campaign_status_check.py ${CMAKE_BINARY_DIR})
set_tests_properties(campaign_status_at_rest PROPERTIES TIMEOUT 300)
# make crate's --check: a valid RO-Crate passes, each breakage of it is named.
add_test(NAME crate_check COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/pipeline/crate_check.py)
# make compare-lammps's jobs: a run another job runs is left alone (the lock lives with the simulation); --nice.
add_test(NAME compare_lammps_jobs COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/pipeline/compare_jobs_check.py)
# The local campaign's schedule: a slot freed once nothing waits goes to the run still going, as threads.
add_test(NAME campaign_schedule COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/pipeline/campaign_schedule_check.py)
set_tests_properties(campaign_schedule PROPERTIES TIMEOUT 120)
# make figures with part of a preset's results committed (stops, points to the campaign) and with all.
add_test(NAME make_figures_from_committed_results COMMAND ${CMAKE_SOURCE_DIR}/tests/pipeline/make_messages.sh ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
# A campaign's programs are the build as it is (PROGRAMS=pinned), never rebuilt mid-campaign.
add_test(NAME pinned_programs COMMAND ${CMAKE_SOURCE_DIR}/tests/pipeline/pinned_programs.sh ${CMAKE_SOURCE_DIR})
# θ_min of a sweep, or the bound a one-sided sweep gives, against the paper's range.
add_test(NAME theta_min_bounds COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/pipeline/onset_check.py)
# The sensitivity campaign's verdicts on the paper's rows, and its stand-ins checked in place of the paper's runs.
add_test(NAME sensitivity_spread_figure COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/paper_figures/sensitivity_spread.py
  --results ${CMAKE_SOURCE_DIR}/data/results/paper --manifest ${CMAKE_SOURCE_DIR}/data/runs/paper/manifest.csv
  --sensitivity ${CMAKE_SOURCE_DIR}/data/results/sensitivity --sensitivity-manifest ${CMAKE_SOURCE_DIR}/data/runs/sensitivity/manifest.csv
  --questions ${CMAKE_SOURCE_DIR}/data/sensitivity-questions.toml --out ${CMAKE_BINARY_DIR}/test-scratch/spread)
add_test(NAME sensitivity_verdicts COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/pipeline/sensitivity_verdicts_check.py ${CMAKE_SOURCE_DIR})
# The committed local-order table drawn (every run in it found in a manifest).
add_test(NAME local_order_figure COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/paper_figures/local_order.py
  --table ${CMAKE_SOURCE_DIR}/data/results/local-order.csv --manifest ${CMAKE_SOURCE_DIR}/data/runs/paper/manifest.csv
  ${CMAKE_SOURCE_DIR}/data/runs/sensitivity/manifest.csv --out ${CMAKE_BINARY_DIR}/test-scratch/local_order)
# make local-order: snapshots checked against their run's logged hashes, then flatchute-bond-order.
add_test(NAME local_order_table COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/pipeline/local_order_check.py ${CMAKE_BINARY_DIR})
# A preset's run, group and preset names: a plain name or refused before anything is written.
add_test(NAME preset_names_refused COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/pipeline/preset_names_check.py)
# make help: every .PHONY target with its one line.
add_test(NAME make_help_lists_every_target COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/pipeline/make_help_check.py)
# A campaign's exit status: 0 when a lock left a run alone, non-zero when a segment failed.
add_test(NAME campaign_exit_status COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/pipeline/campaign_exit_check.py ${CMAKE_BINARY_DIR})
set_tests_properties(campaign_exit_status PROPERTIES TIMEOUT 300)
# A hung simulation (no output, no CPU): killed by the segment's watchdog and resumed; one that always
# hangs failed after three resumes; a paused one (SIGSTOP) left alone.
add_test(NAME campaign_watchdog_resumes_a_hung_run COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/pipeline/campaign_watchdog_check.py ${CMAKE_BINARY_DIR})
set_tests_properties(campaign_watchdog_resumes_a_hung_run PROPERTIES TIMEOUT 300)
# campaign-commit killed half-way: the committed directory as it was.
add_test(NAME campaign_commit_whole_or_nothing COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/pipeline/commit_staging_check.py)
# Edited committed results: named and refused by their readers, read on purpose with --accept-edited.
add_test(NAME committed_results_guarded COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/pipeline/committed_check.py)
# make campaign GROUPS=...: only those groups' runs; an unknown group refused.
add_test(NAME campaign_groups COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/pipeline/campaign_groups_check.py)
# The referee's rows (claims of the paper) on synthetic tables with known answers, each able to fail.
add_test(NAME referee_check_rows COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/pipeline/claims_check.py)
# Each outcome of a pipeline step (ok, failed, a declared output missing, interrupted) as logged and left.
add_test(NAME step_outcomes COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/pipeline/step_check.py)
# make audit's local replay: an output in the repository put back as found, the log read as it was, --no-replay.
add_test(NAME audit_local_replay COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/pipeline/audit_local_check.py)
# The fidelity report's table, parting and figure from series whose numbers are known by hand.
add_test(NAME fidelity_report COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/pipeline/fidelity_report_check.py)
# Every include and pipeline import points down the layers, no Python file edits sys.path (docs/architecture.md).
add_test(NAME includes_point_down_the_layers COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/architecture/check_layers.py)

# The pipeline is a Python package run from the repository's root (`python3 -m pipeline.…`, Make sets
# PYTHONPATH so): every test finds it there, whatever directory CTest starts it in.
get_property(every_test DIRECTORY PROPERTY TESTS)
set_property(TEST ${every_test} APPEND PROPERTY ENVIRONMENT "PYTHONPATH=${CMAKE_SOURCE_DIR}")
