# Few test binaries (link time matters on 2 cores); ctest sees every GoogleTest case.
find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(gammarl_tests
  core/space_test.cpp
  core/options_test.cpp
  core/vector_env_test.cpp
  core/env_checker_test.cpp
  core/fields_test.cpp
  core/image_test.cpp
  envs/tetris/pieces_test.cpp
  envs/tetris/game_test.cpp
  envs/tetris/tetris_env_test.cpp
  envs/tetris/heuristic_test.cpp
  envs/tetris/recording_test.cpp
  envs/classic/cartpole_test.cpp
  envs/classic/pendulum_test.cpp
  envs/chain/chain_test.cpp
  discount/controllers_test.cpp
  algos/ppo/gae_test.cpp
  algos/ppo/normalization_test.cpp
  algos/sac/replay_buffer_test.cpp
  algos/sac/targets_test.cpp
  algos/sac/her_test.cpp
  envs/manipulator/arm_model_test.cpp
  envs/manipulator/reach_env_test.cpp
)
target_compile_options(gammarl_tests PRIVATE ${GAMMARL_WARNINGS})
target_compile_definitions(gammarl_tests PRIVATE GAMMARL_FIXTURES="${CMAKE_CURRENT_SOURCE_DIR}/fixtures")
target_link_libraries(gammarl_tests PRIVATE gammarl_core GTest::gtest GTest::gtest_main)
gtest_discover_tests(gammarl_tests DISCOVERY_TIMEOUT 60)

# Tests of what needs LibTorch, in a binary of their own: loading LibTorch costs ~0.5 s per
# process, and ctest starts one process per test case.
add_executable(gammarl_nn_tests
  nn/blas_test.cpp
  nn/categorical_test.cpp
  nn/actor_critic_test.cpp
  nn/conv_test.cpp
  algos/ppo/fast_actor_critic_test.cpp
  nn/tanh_gaussian_test.cpp
  nn/dense_test.cpp
  algos/sac/sac_test.cpp
  algos/ppo/loss_test.cpp
  algos/ppo/meta_gradient_test.cpp
  algos/ppo/reference_loss.cpp
  nn/reference_tanh_gaussian.cpp
  train/run_config_test.cpp
  train/trainer_test.cpp
  train/policy_test.cpp
  train/adaptive_critic_test.cpp
  train/custom_controller_test.cpp
  train/checkpoint_test.cpp
  train/reliability_test.cpp
  train/ranks_test.cpp
  experiments/aggregate_test.cpp
  experiments/landscape_test.cpp
  experiments/sweep_test.cpp
  experiments/slurm_test.cpp
  experiments/frozen_control_test.cpp
  experiments/report_test.cpp
  experiments/report_damaged_test.cpp
  experiments/compare_runs_test.cpp
)
target_compile_options(gammarl_nn_tests PRIVATE ${GAMMARL_WARNINGS})
target_link_libraries(gammarl_nn_tests PRIVATE gammarl_nn GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json)
# The sweep tests start real `gammarl train` processes.
target_compile_definitions(gammarl_nn_tests PRIVATE GAMMARL_BINARY="$<TARGET_FILE:gammarl>"
                           GAMMARL_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts")
add_dependencies(gammarl_nn_tests gammarl)
gtest_discover_tests(gammarl_nn_tests DISCOVERY_TIMEOUT 60)

# The command line end to end: a trajectory export of the manipulator (JSON with the
# joint and end-effector trajectory).
add_test(NAME Cli.PlayReachExportsATrajectory
         COMMAND sh -c "$<TARGET_FILE:gammarl> play reach-episodic --agent random --episodes 2 --export traj.json && grep -q '\"end_effector\"' traj.json && grep -q '\"trajectory\"' traj.json && grep -q '\"q\"' traj.json"
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
add_test(NAME Cli.ExportRefusesANonManipulatorEnvironment
         COMMAND sh -c "$<TARGET_FILE:gammarl> play CartPole-v1 --agent random --export t.json; test $? -eq 2")
add_test(NAME Cli.DivergedRunExitsWith3
         COMMAND sh -c "rm -rf diverged; $<TARGET_FILE:gammarl> train --config ${PROJECT_SOURCE_DIR}/configs/ppo/cartpole.toml --set run.total_steps=4096 --set ppo.learning_rate=1e30 --out diverged --quiet; test $? -eq 3 && test ! -e diverged/summary.toml"
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
# An empty arm file is one line and exit 2, not MuJoCo's "Press Enter to exit" (which, with
# stdin at its end, exits 1).
add_test(NAME Cli.EmptyArmModelIsAUsageError
         COMMAND sh -c ": > empty_arm.xml; $<TARGET_FILE:gammarl> play reach-episodic --agent random --episodes 1 --set model=$PWD/empty_arm.xml < /dev/null; test $? -eq 2"
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
add_test(NAME Cli.SetRefusesControlCharacters
         COMMAND sh -c "$<TARGET_FILE:gammarl> train --config ${PROJECT_SOURCE_DIR}/configs/ppo/cartpole.toml --print-config --set \"$(printf 'ppo.clip=0.1\\nseed=3')\" 2>&1 | grep -q 'control character (code 10)'"
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
# A full disk: one line, exit 1, the last checkpoint intact and resumable (needs root for the
# tmpfs; skipped otherwise).
add_test(NAME Cli.FullDiskStopsCleanlyAndResumes
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli/disk_full.sh $<TARGET_FILE:gammarl>
                 ${PROJECT_SOURCE_DIR}/configs/ppo/cartpole.toml ${CMAKE_CURRENT_BINARY_DIR}/disk_full)
set_tests_properties(Cli.FullDiskStopsCleanlyAndResumes PROPERTIES SKIP_RETURN_CODE 77)
# kill -9 of a sweep: its trainings stop with it and the re-run is not refused.
add_test(NAME Cli.SweepKilledWithSigkillTakesItsTrainingsAndLeavesNoLock
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli/sweep_kill.sh $<TARGET_FILE:gammarl>
                 ${CMAKE_CURRENT_BINARY_DIR}/sweep_kill)
# Bounded fuzzing (50 s) of the command line: mutated configs, recordings and sweep files,
# and damaged copies of a real sweep's output fed to `report` and `sweep --status`, end with
# exit 0 or 2 (3 for a training that diverges) and one-line errors, never a signal or a hang.
add_test(NAME Cli.FuzzedConfigsAndRecordingsGetCleanErrors
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/fuzz_cli.py $<TARGET_FILE:gammarl>
                 ${PROJECT_SOURCE_DIR}/configs ${CMAKE_CURRENT_BINARY_DIR}/fuzz --seconds 50 --seed 1)
set_tests_properties(Cli.FuzzedConfigsAndRecordingsGetCleanErrors PROPERTIES TIMEOUT 200)
# A sweep on a real single-node Slurm started by the test (munged, slurmctld, slurmd; needs
# root, skipped otherwise): an array task requeued mid-run resumes, and every run's CSVs equal
# the same sweep run locally. The daemons are stopped by their pid files.
add_test(NAME Cli.SlurmSweepWithARequeuedTaskEqualsTheLocalSweep
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/slurm_sweep.sh $<TARGET_FILE:gammarl>
                 ${CMAKE_CURRENT_BINARY_DIR}/slurm_sweep)
set_tests_properties(Cli.SlurmSweepWithARequeuedTaskEqualsTheLocalSweep PROPERTIES
                     SKIP_RETURN_CODE 77 TIMEOUT 600)
# Data-parallel PPO over a real `mpirun -np 2` (docs/cluster.md): 2 ranks x E envs equal one
# process x 2E envs (episodes byte for byte, updates within 1e-5), identical ranks, exact
# resume; skipped without mpirun or MPI.
add_test(NAME Cli.MpiDataParallelEqualsOneProcessWithAllTheEnvironments
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli/mpi_train.sh $<TARGET_FILE:gammarl>
                 ${PROJECT_SOURCE_DIR}/tests/fixtures/tiny_ppo_cartpole.toml
                 ${PROJECT_SOURCE_DIR}/configs/ppo/tetris.toml
                 ${PROJECT_SOURCE_DIR}/configs/sac/pendulum.toml ${CMAKE_CURRENT_BINARY_DIR}/mpi_train)
set_tests_properties(Cli.MpiDataParallelEqualsOneProcessWithAllTheEnvironments PROPERTIES
                     SKIP_RETURN_CODE 77 TIMEOUT 300)
# Extending a run (docs/cli.md): the refusals, and an extended SAC run equals the longer run.
add_test(NAME Cli.ExtendAFinishedRun
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli/extend_run.sh $<TARGET_FILE:gammarl>
                 ${PROJECT_SOURCE_DIR}/configs/ppo/cartpole.toml
                 ${PROJECT_SOURCE_DIR}/configs/sac/pendulum.toml ${CMAKE_CURRENT_BINARY_DIR}/extend_run)
# The decisive study's runs kept across machines (scripts/decisive_data.sh): saved without
# checkpoints, restored, and skipped by the same sweep command.
add_test(NAME Cli.DecisiveDataSavesAndRestoresFinishedRuns
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli/decisive_data.sh $<TARGET_FILE:gammarl>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/decisive_data)
# The decisive study's verdict rules (scripts/claims.py) on synthetic sweeps with known answers.
add_test(NAME Scripts.ClaimsVerdictsOnSweepsWithKnownAnswers
         COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/scripts)
# The exit codes of docs/cli.md (0, 1, 2, 130) and --version, recorded in summary.toml.
add_test(NAME Cli.ExitCodes
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli/exit_codes.sh $<TARGET_FILE:gammarl>
                 ${PROJECT_SOURCE_DIR}/configs/ppo/cartpole.toml ${CMAKE_CURRENT_BINARY_DIR}/exit_codes)

# Issue 33: every bad value refused before anything is made (configs, overrides, threads,
# eval on an emptied config.toml, whole sweep plans); one training per run folder and
# read-only folders; signals while LibTorch loads; address-space limits (docs/reliability.md).
# Issue 39: --help, --version and envs start without LibTorch and say what the whole program says;
# SAC trains, evaluates and exports without LibTorch; PPO loads it (libgammarl_torch.so).
add_test(NAME Cli.LibTorchLoadsOnlyForPpo
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli/startup.sh $<TARGET_FILE:gammarl>
                 ${PROJECT_SOURCE_DIR}/configs/sac/pendulum.toml
                 ${PROJECT_SOURCE_DIR}/configs/ppo/cartpole.toml ${CMAKE_CURRENT_BINARY_DIR}/startup)
add_test(NAME Cli.BadValuesAreRefusedBeforeAnythingIsMade
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli/refusals.sh $<TARGET_FILE:gammarl>
                 ${PROJECT_SOURCE_DIR}/configs/ppo/cartpole.toml
                 ${PROJECT_SOURCE_DIR}/configs/paper/tetris.toml ${CMAKE_CURRENT_BINARY_DIR}/refusals)
add_test(NAME Cli.OneTrainingPerRunFolder
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_folder_lock.sh $<TARGET_FILE:gammarl>
                 ${PROJECT_SOURCE_DIR}/configs/ppo/cartpole.toml ${CMAKE_CURRENT_BINARY_DIR}/run_folder_lock)
add_test(NAME Cli.SignalsWhileStartingAreCleanStops
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli/early_signals.sh $<TARGET_FILE:gammarl>
                 ${PROJECT_SOURCE_DIR}/configs/ppo/cartpole.toml ${CMAKE_CURRENT_BINARY_DIR}/early_signals)
add_test(NAME Cli.AddressSpaceLimitsFailCleanlyNeverHang
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli/memory_limit.sh $<TARGET_FILE:gammarl>
                 ${PROJECT_SOURCE_DIR}/configs/ppo/cartpole.toml ${CMAKE_CURRENT_BINARY_DIR}/memory_limit)
set_tests_properties(Cli.AddressSpaceLimitsFailCleanlyNeverHang PROPERTIES TIMEOUT 400)

# Issue 34: the gamma benchmark's plans, its suite script and its report (docs/gamma-benchmark.md).
add_test(NAME Cli.GammaBenchmarkSuiteRunsAndReports
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli/gamma_benchmark.sh $<TARGET_FILE:gammarl>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/gamma_benchmark)
set_tests_properties(Cli.GammaBenchmarkSuiteRunsAndReports PROPERTIES TIMEOUT 300)

# Issue 36: population-based training of gamma (`gammarl pbt`, the sweep strategy pbt): the
# exploit copies, in-process equals processes, an interrupted population continues exactly.
add_test(NAME Cli.PbtPopulationExploitsResumesAndSweeps
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli/pbt.sh $<TARGET_FILE:gammarl>
                 ${PROJECT_SOURCE_DIR}/configs/ppo/cartpole.toml ${CMAKE_CURRENT_BINARY_DIR}/pbt)
set_tests_properties(Cli.PbtPopulationExploitsResumesAndSweeps PROPERTIES TIMEOUT 300)

# Issue 37: your environment in C++ against the installed tree (find_package(gammarl),
# examples/cpp): the library API and a CLI plug-in, with the plug-in's refusals.
add_test(NAME Cli.OwnEnvironmentInstalledLibraryAndPlugin
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli/own_env_cpp.sh ${CMAKE_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/own_env_cpp)
set_tests_properties(Cli.OwnEnvironmentInstalledLibraryAndPlugin PROPERTIES TIMEOUT 600)

# The Python package (docs/python.md): its tests with pytest, and the example, on a tiny budget.
if(TARGET _gammarl)
  set(GAMMARL_PYTHON_ENV "PYTHONPATH=${GAMMARL_PYTHON_PATH};GAMMARL_BINARY=$<TARGET_FILE:gammarl>;GAMMARL_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  add_test(NAME Python.Pytest
           COMMAND ${GAMMARL_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  add_test(NAME Python.ExampleReinforceWithTheAdaptiveDiscount
           COMMAND ${GAMMARL_PYTHON} ${PROJECT_SOURCE_DIR}/examples/python/reinforce_adaptive.py --iterations 5)
  # Issue 37: your own environment, in Python, trained by the C++ PPO.
  add_test(NAME Python.ExampleOwnEnvironment
           COMMAND ${GAMMARL_PYTHON} ${PROJECT_SOURCE_DIR}/examples/python/own_env.py --steps 20000)
  # Issue 37: the CleanRL-style script, where torch is importable (Debian's python3-torch; not
  # one of setup.sh's packages: its discount step is tested without torch in Python.Pytest).
  execute_process(COMMAND ${GAMMARL_PYTHON} -c "import torch" RESULT_VARIABLE GAMMARL_NO_TORCH
                  OUTPUT_QUIET ERROR_QUIET)
  if(GAMMARL_NO_TORCH EQUAL 0)
    add_test(NAME Python.ExampleCleanRlPpoWithTheAdaptiveDiscount
             COMMAND ${GAMMARL_PYTHON} ${PROJECT_SOURCE_DIR}/examples/cleanrl/ppo_discount.py
                     --total-timesteps 10240)
    set_tests_properties(Python.ExampleCleanRlPpoWithTheAdaptiveDiscount PROPERTIES
                         ENVIRONMENT "${GAMMARL_PYTHON_ENV}" TIMEOUT 300)
  endif()
  # Issue 37: pip install . into a fresh venv, the tests against the installed copy, a wheel.
  add_test(NAME Python.PipInstallIntoAFreshVenv
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli/pip_install.sh ${GAMMARL_PYTHON} ${CMAKE_BINARY_DIR}
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/pip_install)
  set_tests_properties(Python.Pytest Python.ExampleReinforceWithTheAdaptiveDiscount
                       Python.ExampleOwnEnvironment Python.PipInstallIntoAFreshVenv PROPERTIES
                       ENVIRONMENT "${GAMMARL_PYTHON_ENV}" TIMEOUT 300)
endif()

# Learning checks (issue 33): a broken update fails CI, not only the docs' curves. PPO on
# CartPole-v1 (the RL-Zoo config, fast path, 100k steps, ~5 s): the 10-episode mean return
# reaches 475, the measure of docs/ppo.md (seeds 1-8 reach it by 51k). SAC on Pendulum-v1
# (6k of docs/sac.md's 20k steps, ~35 s): the last 10 episodes' mean return >= -250
# (seeds 1-5 at 6k: -133, -187, -163, -158, -156).
add_test(NAME Learning.PpoCartPoleReaches475
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/learning_check.py $<TARGET_FILE:gammarl>
                 ${PROJECT_SOURCE_DIR}/configs/ppo/cartpole.toml ${CMAKE_CURRENT_BINARY_DIR}/learning_ppo
                 --steps 100000 --seed 1 --threshold 475 --measure reach)
set_tests_properties(Learning.PpoCartPoleReaches475 PROPERTIES TIMEOUT 120)
add_test(NAME Learning.SacPendulumReachesMinus250
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/learning_check.py $<TARGET_FILE:gammarl>
                 ${PROJECT_SOURCE_DIR}/configs/sac/pendulum.toml ${CMAKE_CURRENT_BINARY_DIR}/learning_sac
                 --steps 6000 --seed 1 --threshold -250 --measure final --set run.env_threads=1)
set_tests_properties(Learning.SacPendulumReachesMinus250 PROPERTIES TIMEOUT 180)
# Issue 38: PPO on continuous actions (configs/ppo/pendulum.toml, 100k steps, ~6 s): the last
# 10 episodes' mean return >= -400 (seeds 1-3 over the last tenth: -186, -252, -268).
add_test(NAME Learning.PpoPendulumReachesMinus400
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/learning_check.py $<TARGET_FILE:gammarl>
                 ${PROJECT_SOURCE_DIR}/configs/ppo/pendulum.toml ${CMAKE_CURRENT_BINARY_DIR}/learning_ppo_pendulum
                 --steps 100000 --seed 1 --threshold -400 --measure final)
set_tests_properties(Learning.PpoPendulumReachesMinus400 PROPERTIES TIMEOUT 180)

# Issue 35: the golden runs (tests/golden/cases.txt): PPO CartPole and Tetris and SAC reach
# with HER, under fixed, progressive, adaptive and its variants, give the committed
# episodes.csv and updates.csv byte for byte.
add_test(NAME Cli.GoldenRunsGiveTheirCommittedFilesByteForByte
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli/golden.sh $<TARGET_FILE:gammarl>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/golden)
set_tests_properties(Cli.GoldenRunsGiveTheirCommittedFilesByteForByte PROPERTIES TIMEOUT 300)
