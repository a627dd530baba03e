cpu: "AMD EPYC"
cores: 2
memory_gib: 23.5
date: 2026-12-15T18:13:28Z
commit: b47e99c
