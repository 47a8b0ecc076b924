# The soak's picture (tools/soak.sh): resident memory of the world and the
# planner, and each planned cycle's wall time, against time; planner
# restarts and CPU hogs marked. Variables (-e): samples, cycles, events
# (the CSVs), out (PNG), title.
set terminal pngcairo size 1000,700 font 'sans,10'
set output out
set datafile separator ','
set multiplot layout 2,1 title title
set key top left horizontal
set grid
set xlabel 'time (min)'
set ylabel 'resident memory (MB)'
stats samples using ($2/1024) every ::1 nooutput
pm = STATS_max
stats samples using ($3/1024) every ::1 nooutput
ytop = 1.25 * (STATS_max > pm ? STATS_max : pm)
set yrange [0:ytop]
plot samples using ($1/60):($2/1024) every ::1 with lines lw 2 lc '#1f4fbf' title 'planner', \
     samples using ($1/60):($3/1024) every ::1 with lines lw 2 lc '#c0392b' title 'world', \
     events using ($1/60):(strstrt(strcol(2), 'restart') ? ytop : 1/0) every ::1 with impulses lc '#999999' title 'planner restart', \
     events using ($1/60):(strstrt(strcol(2), 'hog') ? ytop : 1/0) every ::1 with impulses lw 3 lc '#e67e22' title 'CPU hog starts'
set ylabel 'planning wall time a cycle (ms)'
set yrange [0:*]
plot cycles using ($1/60):3 every ::1 with points pt 7 ps 0.3 lc '#1f4fbf' title 'planned cycle', \
     cycles using ($1/60):($4 == 1 ? $3 : 1/0) every ::1 with points pt 7 ps 0.6 lc '#c0392b' title 'deadline missed'
unset multiplot
