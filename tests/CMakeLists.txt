include(GoogleTest)
# Unit tests of lib/ (engine).
add_subdirectory(lib)
# Unit tests of stats/ (statistics library and its CLI).
add_subdirectory(stats)
# Study runner: config, seeding, results folder, resume, shards, merge.
add_subdirectory(study)
# Reports: Markdown, CSV, SVG.
add_subdirectory(reports)
# Reliability: bad-input corpus, faults (kill -9, failing writes, locks), scale.
add_subdirectory(reliability)
# Golden result hashes of small studies: the engine's behaviour, pinned bit for bit.
add_subdirectory(golden)
# The portable (x86-64-v2) build's result files against this build's.
add_subdirectory(portable)
