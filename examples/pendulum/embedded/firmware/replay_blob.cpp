// The replay input (tests/data/pendulum_replay.bin) linked in as is, in its own section (the
// linker script places it outside the firmware's flash budget). PENDULUM_REPLAY_BLOB is its path.
#ifndef PENDULUM_REPLAY_BLOB
#error "define PENDULUM_REPLAY_BLOB (the path of pendulum_replay.bin)"
#endif

asm(".section .replay_data, \"a\"\n"
    ".balign 8\n"
    ".global pendulum_replay_blob\n"
    "pendulum_replay_blob:\n"
    ".incbin \"" PENDULUM_REPLAY_BLOB
    "\"\n"
    ".previous\n");
