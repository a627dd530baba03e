cpu: "AMD EPYC"
cores: 2
memory_gib: 23.5
date: 2026-12-15T05:52:58Z
commit: 6ad0435
