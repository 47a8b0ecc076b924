# Cycle wall times of a real-time run (tools/cassie-realtime.sh): each
# cycle's time from the state's arrival to the action, the deadline, and
# the simulated seconds the cycle searched. Variables: f, o, term, dl, load.
set terminal term size 1000,380 font 'sans,10'
set output o
set datafile separator ','
set key top right font ',9'
set grid ytics lc '#dddddd'
set xlabel 'cycle (0.3 s each)'
set ylabel 'wall time per cycle (ms)'
set y2label 'simulated s searched'
set yrange [0:dl * 1.25]
set y2range [0:40]
set ytics nomirror
set y2tics 0,10,30
set title sprintf("Cassie MCDS on the field over LCM in real time (load average %s at the start)", load)
plot f using 1:2 every ::1 with impulses lw 2 lc rgb '#1f4fbf' title 'cycle wall time', \
     dl with lines dt 2 lw 2 lc rgb '#c0392b' title sprintf('deadline %g ms', dl), \
     f using 1:5 every ::1 axes x1y2 with lines lc rgb '#999999' title 'simulated s searched (right)'
