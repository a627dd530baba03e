# RPG stereo DAVIS (Zhou et al., ECCV 2018), sequence "bin" as ESVO uses it (rpg_*_edited).
# Expected layout under --data-root: the RPG text folder rpg/bin/ (events_left.txt,
# events_right.txt, calib/left.yaml, calib/right.yaml, groundtruth.txt); see README "Datasets".
name: rpg_bin
paper_name: bin
dataset: rpg
path: rpg/bin
window_absolute: false
window_start_s: 0
window_end_s: 0
twin_preset: rpg_bin
