# A Figure 3 panel with the planners beyond the paper (see tools/robust-figure.sh,
# which sets dir, out (without extension), term, ext, world, trials, tau).
# A curve whose file is empty (no MCDS with samples or with a fall
# discount in a deterministic panel) draws nothing.
if (term eq 'svg') {
  set terminal svg size 1000,420 dynamic font 'sans,12' background '#ffffff'
} else {
  set terminal term size 1000,420 font 'sans,10'
}
set output out.'.'.ext
t2 = system('test -s '.dir.'/mcds2.dat && echo 1 || echo 0') eq '1' ? 'MCDS, 2 noise samples' : ''
tt = system('test -s '.dir.'/mcdst.dat && echo 1 || echo 0') eq '1' ? sprintf('MCDS, falls discounted (tau %s s)', tau) : ''
tu = system('test -s '.dir.'/ucttau.dat && echo 1 || echo 0') eq '1' ? sprintf('UCT best plan, falls discounted (tau %s s)', tau) : ''
set datafile missing 'NaN'
set key top right font ',9' samplen 2.5 noopaque
set grid ytics lc '#dddddd'
set bars 1.0
set xlabel 'planning horizon (s)'
set xrange [0:5]
set multiplot layout 1,2 title sprintf('%s, budget 30 simulated s per cycle, %s trials per point (base seed 1), 95%% intervals', world, trials) font ',11'
set title 'success rate'
set yrange [0:1.15]
set ytics 0,0.2,1
plot dir.'/uct.dat' using 1:2 with lines lc rgb '#777777' lw 2 dt 2 title 'UCT (paper)', \
     dir.'/uct.dat' using 1:2:3:4 with yerrorbars lc rgb '#777777' pt 6 ps 0.5 notitle, \
     dir.'/mcds.dat' using 1:2 with lines lc rgb '#1f4fbf' lw 2 dt 2 title 'MCDS (paper)', \
     dir.'/mcds.dat' using 1:2:3:4 with yerrorbars lc rgb '#1f4fbf' pt 6 ps 0.5 notitle, \
     dir.'/mcds2.dat' using ($1+0.04):2 with lines lc rgb '#8e44ad' lw 2 title t2, \
     dir.'/mcds2.dat' using ($1+0.04):2:3:4 with yerrorbars lc rgb '#8e44ad' pt 7 ps 0.5 notitle, \
     dir.'/sampling.dat' using ($1-0.04):2 with lines lc rgb '#c0392b' lw 2 title 'predictive sampling', \
     dir.'/sampling.dat' using ($1-0.04):2:3:4 with yerrorbars lc rgb '#c0392b' pt 5 ps 0.5 notitle, \
     dir.'/mcdst.dat' using ($1+0.08):2 with lines lc rgb '#16a085' lw 2 title tt, \
     dir.'/mcdst.dat' using ($1+0.08):2:3:4 with yerrorbars lc rgb '#16a085' pt 9 ps 0.6 notitle, \
     dir.'/ucttau.dat' using ($1-0.08):2 with lines lc rgb '#d68910' lw 2 title tu, \
     dir.'/ucttau.dat' using ($1-0.08):2:3:4 with yerrorbars lc rgb '#d68910' pt 11 ps 0.6 notitle
set title 'velocity error of the successful trials (m/s)'
set yrange [0:*]
set ytics auto
plot dir.'/uct.dat' using 1:5 with lines lc rgb '#777777' lw 2 dt 2 title 'UCT (paper)', \
     dir.'/uct.dat' using 1:5:6:7 with yerrorbars lc rgb '#777777' pt 6 ps 0.5 notitle, \
     dir.'/mcds.dat' using 1:5 with lines lc rgb '#1f4fbf' lw 2 dt 2 title 'MCDS (paper)', \
     dir.'/mcds.dat' using 1:5:6:7 with yerrorbars lc rgb '#1f4fbf' pt 6 ps 0.5 notitle, \
     dir.'/mcds2.dat' using ($1+0.04):5 with lines lc rgb '#8e44ad' lw 2 title t2, \
     dir.'/mcds2.dat' using ($1+0.04):5:6:7 with yerrorbars lc rgb '#8e44ad' pt 7 ps 0.5 notitle, \
     dir.'/sampling.dat' using ($1-0.04):5 with lines lc rgb '#c0392b' lw 2 title 'predictive sampling', \
     dir.'/sampling.dat' using ($1-0.04):5:6:7 with yerrorbars lc rgb '#c0392b' pt 5 ps 0.5 notitle, \
     dir.'/mcdst.dat' using ($1+0.08):5 with lines lc rgb '#16a085' lw 2 title tt, \
     dir.'/mcdst.dat' using ($1+0.08):5:6:7 with yerrorbars lc rgb '#16a085' pt 9 ps 0.6 notitle, \
     dir.'/ucttau.dat' using ($1-0.08):5 with lines lc rgb '#d68910' lw 2 title tu, \
     dir.'/ucttau.dat' using ($1-0.08):5:6:7 with yerrorbars lc rgb '#d68910' pt 11 ps 0.6 notitle
unset multiplot
