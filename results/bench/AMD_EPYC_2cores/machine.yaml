cpu: "AMD EPYC"
cores: 2
memory_gib: 23.5
date: 2026-12-14T23:46:25Z
commit: b464190
