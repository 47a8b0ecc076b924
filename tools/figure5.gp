# Draws the analogue of the paper's Figure 5 (Cassie, success rate and
# velocity error against horizon) from the panel files tools/figure5.sh
# writes. Variables (set with -e): dir, term, ext, place (the terrain's
# name in the title), budget, trials, panels (the planners drawn, one
# panel each: 'uct mcds' or 'uct mcds sampling'; 'robot' is MCDS with
# --preset robot), the blind
# baseline b0/b0lo/b0hi, axis ranges xmax, vmax.
n = words(panels)
wide = 500 * n
if (term eq 'svg') {
  set terminal svg size wide,420 dynamic font 'sans,12' background '#ffffff'
} else {
  set terminal term size wide,420 font 'sans,10'
}
set datafile missing 'NaN'
set key top center horizontal font ',9' samplen 2.5 width -1 noopaque
set grid ytics lc '#dddddd'
set yrange [0:1.22]
set ytics 0,0.2,1 nomirror tc '#1f4fbf'
set y2tics nomirror tc '#c0392b'
set ylabel 'success rate' tc '#1f4fbf'
set y2label 'velocity error (m/s)' tc '#c0392b'
set bars 1.0
blue = '#1f4fbf'; red = '#c0392b'; grey = '#777777'
set style fill transparent solid 0.15 noborder

set output dir.'/fig5.'.ext
set multiplot layout 1,n title sprintf("Cassie through the %s: success rate and velocity error against planning horizon\n(budget %s simulated s per cycle, deterministic world, at least %s trials per point, 95%% intervals)", place, budget, trials) font ',11'
set xlabel 'planning horizon (s)'
set xrange [0:xmax]
set y2range [0:vmax]
do for [p in panels] {
  f = dir.'/fig5_'.p.'.dat'
  set title ((p eq 'uct') ? 'UCT' : (p eq 'mcds') ? 'MCDS' : (p eq 'sampling') ? 'predictive sampling' : (p eq 'robot') ? 'MCDS, --preset robot' : p)
  plot '+' using 1:(b0lo):(b0hi) with filledcurves lc rgb grey notitle, \
       b0 with lines lc rgb grey dt 3 lw 1.5 title 'blind walker', \
       f using 1:2 with lines lc rgb blue lw 2 title 'success rate', \
       f using 1:2:3:4 with yerrorbars lc rgb blue pt 7 ps 0.6 notitle, \
       f using 1:5 axes x1y2 with lines lc rgb red dt 2 lw 2 title 'velocity error', \
       f using 1:5:6:7 axes x1y2 with yerrorbars lc rgb red pt 5 ps 0.5 notitle
}
unset multiplot
