cpu: "AMD EPYC"
cores: 2
memory_gib: 23.5
date: 2026-12-22T05:24:59Z
commit: d7daaac
