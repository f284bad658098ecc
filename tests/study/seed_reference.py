#!/usr/bin/env python3
"""Independent reference for mightysim's trial seeds (docs/formats.md, "Trial seeds").

    h    = splitmix64(study_seed)
    h    = splitmix64(h ^ fnv1a64(condition name, UTF-8 bytes))
    seed = splitmix64(h ^ run)            # run index from 0

Prints the expected values used by seed_test.cpp.
"""

MASK = (1 << 64) - 1


def splitmix64(x):
    x = (x + 0x9E3779B97F4A7C15) & MASK
    x = ((x ^ (x >> 30)) * 0xBF58476D1CE4E5B9) & MASK
    x = ((x ^ (x >> 27)) * 0x94D049BB133111EB) & MASK
    return x ^ (x >> 31)


def fnv1a64(text):
    h = 0xCBF29CE484222325
    for byte in text.encode("utf-8"):
        h ^= byte
        h = (h * 0x100000001B3) & MASK
    return h


def trial_seed(study_seed, condition, run):
    h = splitmix64(study_seed)
    h = splitmix64(h ^ fnv1a64(condition))
    return splitmix64(h ^ run)


CASES = [(1, "ff", 0), (1, "ff", 1), (1, "td1", 0), (1, "td2", 29), (0, "ff", 0),
         (42, "fast", 7), (18446744073709551615, "td2", 0)]

if __name__ == "__main__":
    print(f"fnv1a64('') = {fnv1a64(''):#018x}, fnv1a64('ff') = {fnv1a64('ff'):#018x}")
    print(f"splitmix64(0) = {splitmix64(0):#018x}")
    for s, c, k in CASES:
        print(f"  {{{s}ULL, \"{c}\", {k}, {trial_seed(s, c, k)}ULL}},")
