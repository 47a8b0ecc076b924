package mcplan.spy;

import java.awt.BasicStroke;
import java.awt.Color;
import java.awt.Font;
import java.awt.FontMetrics;
import java.awt.Graphics;
import java.awt.Graphics2D;
import java.awt.RenderingHints;
import java.awt.geom.AffineTransform;
import java.awt.geom.Path2D;
import java.awt.geom.Point2D;
import java.io.IOException;
import java.lang.reflect.Field;
import java.util.Arrays;
import java.util.Locale;
import java.util.concurrent.atomic.AtomicLong;
import javax.swing.JPanel;

import lcm.lcm.LCM;
import lcm.lcm.LCMDataInputStream;
import lcm.lcm.LCMSubscriber;
import mcplan.planner_plan_t;
import mcplan.robot_state_t;
import mcplan.terrain_t;

/**
 * The live picture. Threads: LCM's receive thread decodes each message and
 * publishes a new immutable Snapshot through a volatile field, then asks
 * Swing for a repaint; Swing coalesces repaint requests, so when messages
 * come faster than frames are drawn the frames in between are dropped, not
 * queued, and nothing the plugin does on the LCM thread waits for Swing.
 * paintComponent (Swing's thread) draws whatever snapshot is newest.
 *
 * biped2d is drawn from the side (x forward, z up), other domains from
 * above (x forward, y left). The ground comes from terrain_t: platforms,
 * and boxes when the terrain message carries them (fields n_boxes, box_x,
 * box_y, box_yaw, box_hx, box_hy, read by reflection so that this plugin
 * works with terrain messages with and without obstacle lists).
 */
public final class PlanView extends JPanel implements LCMSubscriber {
  private static final long serialVersionUID = 1L;

  // Colours the headless check (Shot) looks for; keep them distinct.
  public static final Color SKY = new Color(246, 248, 251);
  public static final Color GROUND = new Color(121, 101, 79);
  public static final Color BOX = new Color(64, 64, 64);
  public static final Color ROBOT = new Color(214, 39, 40);
  public static final Color TRAIL = new Color(127, 127, 127);
  /** Plan segments, by action index. */
  public static final Color[] ACTION = {
    new Color(31, 119, 180), new Color(255, 127, 14), new Color(44, 160, 44),
    new Color(148, 103, 189), new Color(227, 119, 194), new Color(188, 189, 34),
    new Color(23, 190, 207), new Color(0, 0, 128), new Color(218, 165, 32),
    new Color(0, 128, 128), new Color(200, 0, 200), new Color(50, 205, 50),
    new Color(75, 0, 130), new Color(250, 128, 114), new Color(70, 130, 180),
    new Color(154, 205, 50)
  };
  static final int TRAIL_MAX = 4000;

  /** What one frame draws; never changed once published. */
  public static final class Snapshot {
    public final String domain;
    public final planner_plan_t plan;   // newest valid plan, or null
    public final terrain_t terrain;     // newest valid terrain, or null
    public final robot_state_t state;   // newest valid state, or null
    public final double[] trailH, trailV; // robot positions so far (view coords)
    public final long runId;
    public final long plans, states, terrains, rejected;

    Snapshot(String domain, planner_plan_t plan, terrain_t terrain, robot_state_t state,
             double[] trailH, double[] trailV, long runId, long plans, long states,
             long terrains, long rejected) {
      this.domain = domain;
      this.plan = plan;
      this.terrain = terrain;
      this.state = state;
      this.trailH = trailH;
      this.trailV = trailV;
      this.runId = runId;
      this.plans = plans;
      this.states = states;
      this.terrains = terrains;
      this.rejected = rejected;
    }

    /** Seen from above (x, y) rather than from the side (x, z). */
    public boolean top() {
      return !"biped2d".equals(domain);
    }

    /** The robot now, in view coordinates {h, v}; null if unknown. The
     * plan's state (it comes with the feet, and the plan starts there),
     * else the newest state. */
    public double[] robot() {
      if (plan != null) return new double[] {plan.x, top() ? plan.y : plan.z};
      if (state != null && !top()) return new double[] {state.x, state.z};
      return null;
    }
  }

  /** The mapping of one painted frame: pixel = (h - h0) * s, (v0 - v) * s. */
  public static final class Frame {
    public final Snapshot snap;
    public final double h0, v0, scale;

    Frame(Snapshot snap, double h0, double v0, double scale) {
      this.snap = snap;
      this.h0 = h0;
      this.v0 = v0;
      this.scale = scale;
    }

    public Point2D toPixel(double h, double v) {
      return new Point2D.Double((h - h0) * scale, (v0 - v) * scale);
    }
  }

  private final LCM lcm;
  private final String chPlan, chState, chTerrain;
  private volatile Snapshot snap =
      new Snapshot("", null, null, null, new double[0], new double[0], 0, 0, 0, 0, 0);
  private volatile Frame painted;
  private final AtomicLong frames = new AtomicLong();
  // The longest time one message took on the LCM thread, and one frame on
  // Swing's, ns: both must stay far below the 0.3 s cycle.
  private final AtomicLong maxHandle = new AtomicLong(), maxPaint = new AtomicLong();
  private final AtomicLong sumPaint = new AtomicLong();
  // Written only on the LCM thread.
  private double[] trailH = new double[0], trailV = new double[0];
  private int lastTrailCycle = -1;
  private long lastTrailRun;

  /** A view listening on `chPlan` and the state and terrain channels named
   * like it (MCPLAN_PLAN: MCPLAN_STATE, MCPLAN_TERRAIN), or as the system
   * properties mcplan.spy.state / mcplan.spy.terrain say; the LCM URL is
   * mcplan.lcm.url, else LCM's default (LCM_DEFAULT_URL). */
  public static PlanView open(String chPlan) throws IOException {
    String url = System.getProperty("mcplan.lcm.url", "");
    LCM lcm = url.isEmpty() ? new LCM() : new LCM(url);
    String prefix = chPlan.endsWith("PLAN") ? chPlan.substring(0, chPlan.length() - 4) : "MCPLAN_";
    return new PlanView(lcm, chPlan,
        System.getProperty("mcplan.spy.state", prefix + "STATE"),
        System.getProperty("mcplan.spy.terrain", prefix + "TERRAIN"));
  }

  PlanView(LCM lcm, String chPlan, String chState, String chTerrain) {
    this.lcm = lcm;
    this.chPlan = chPlan;
    this.chState = chState;
    this.chTerrain = chTerrain;
    setBackground(SKY);
    setPreferredSize(new java.awt.Dimension(900, 420));
    lcm.subscribe(chPlan, this);
    lcm.subscribe(chState, this);
    lcm.subscribe(chTerrain, this);
  }

  public void close() {
    lcm.close();
  }

  public Snapshot snapshot() {
    return snap;
  }

  /** The last frame painted (null before the first). */
  public Frame lastFrame() {
    return painted;
  }

  public long framesPainted() {
    return frames.get();
  }

  /** Longest seconds one message took to decode (LCM thread) / one frame to paint. */
  public double maxHandleSeconds() {
    return maxHandle.get() * 1e-9;
  }

  public double maxPaintSeconds() {
    return maxPaint.get() * 1e-9;
  }

  public double meanPaintSeconds() {
    long n = frames.get();
    return n > 0 ? sumPaint.get() * 1e-9 / n : 0;
  }

  private static void raise(AtomicLong max, long v) {
    long m;
    while (v > (m = max.get()) && !max.compareAndSet(m, v)) {
      // another thread raised it meanwhile; try again
    }
  }

  // ---------------------------------------------------------------- LCM thread

  @Override
  public void messageReceived(LCM l, String channel, LCMDataInputStream ins) {
    long t0 = System.nanoTime();
    Snapshot s = snap;
    Snapshot next;
    try {
      if (channel.equals(chPlan)) next = withPlan(s, new planner_plan_t(ins));
      else if (channel.equals(chState)) next = withState(s, new robot_state_t(ins));
      else if (channel.equals(chTerrain)) next = withTerrain(s, new terrain_t(ins));
      else return;
    } catch (IOException | RuntimeException e) {
      next = null; // another type, truncated, or lengths out of range
    }
    if (next == null)
      next = new Snapshot(s.domain, s.plan, s.terrain, s.state, s.trailH, s.trailV,
          s.runId, s.plans, s.states, s.terrains, s.rejected + 1);
    snap = next;
    repaint(); // thread-safe; requests coalesce
    raise(maxHandle, System.nanoTime() - t0);
  }

  static String name(byte[] b, int off) {
    int n = 0;
    while (n < 16 && off + n < b.length && b[off + n] != 0) n++;
    StringBuilder sb = new StringBuilder();
    for (int i = 0; i < n; i++) {
      int c = b[off + i] & 0xff;
      sb.append(c >= 0x20 && c < 0x7f ? (char) c : '?');
    }
    return sb.toString();
  }

  static boolean finite(double... v) {
    for (double d : v)
      if (!Double.isFinite(d)) return false;
    return true;
  }

  /** A plan worth drawing: lengths in range, indices in the table, finite. */
  static boolean valid(planner_plan_t p) {
    if (p.plan_len < 0 || p.plan_len > planner_plan_t.MAX_PLAN) return false;
    if (p.n_points != 0 && p.n_points != p.plan_len + 1) return false;
    if (p.n_actions < 1 || p.n_actions > planner_plan_t.MAX_ACTIONS) return false;
    if (!finite(p.t, p.x, p.y, p.z, p.yaw, p.period)) return false;
    for (int l = 0; l < 2; l++)
      if (!finite(p.foot_x[l], p.foot_y[l], p.foot_z[l])) return false;
    if (p.executing < 0 || p.executing >= p.n_actions || p.action < 0 || p.action >= p.n_actions)
      return false;
    for (int k = 0; k < p.plan_len; k++)
      if (p.plan[k] < 0 || p.plan[k] >= p.n_actions) return false;
    for (int k = 0; k < p.n_points; k++)
      if (!finite(p.px[k], p.py[k], p.pz[k], p.ptime[k])) return false;
    return p.rollouts >= 0 && p.falls >= 0 && p.falls <= p.rollouts;
  }

  private Snapshot withPlan(Snapshot s, planner_plan_t p) {
    if (!valid(p)) return null;
    String dom = name(p.domain, 0);
    Snapshot t = new Snapshot(dom, p, s.terrain, s.state, s.trailH, s.trailV, s.runId,
        s.plans + 1, s.states, s.terrains, s.rejected);
    // Seen from above, the trail comes from the plans (the state message
    // has no y); from the side, from the states.
    return t.top() ? trail(t, p.run_id, p.cycle, p.x, p.y) : t;
  }

  private Snapshot withState(Snapshot s, robot_state_t m) {
    if (!finite(m.t, m.x, m.z, m.height, m.pitch, m.vx) || m.cycle < 0) return null;
    String dom = name(m.domain, 0);
    Snapshot t = new Snapshot(dom, s.plan, s.terrain, m, s.trailH, s.trailV, s.runId,
        s.plans, s.states + 1, s.terrains, s.rejected);
    return t.top() ? t : trail(t, m.run_id, m.cycle, m.x, m.z);
  }

  private Snapshot withTerrain(Snapshot s, terrain_t m) {
    if (m.n_platforms < 0 || m.n_platforms > terrain_t.MAX_PLATFORMS) return null;
    for (int i = 0; i < m.n_platforms; i++)
      if (!finite(m.x0[i], m.x1[i], m.z[i]) || !(m.x0[i] < m.x1[i])) return null;
    return new Snapshot(name(m.domain, 0), s.plan, m, s.state, s.trailH, s.trailV, s.runId,
        s.plans, s.states, s.terrains + 1, s.rejected);
  }

  /** The path so far: one point per cycle; a new run (or a cycle from the
   * past) starts it again. Copied, so published snapshots never change. */
  private Snapshot trail(Snapshot s, long run, int cycle, double h, double v) {
    if (run != lastTrailRun || cycle < lastTrailCycle) {
      trailH = new double[0];
      trailV = new double[0];
    } else if (cycle == lastTrailCycle) {
      return s; // a resent state
    }
    lastTrailRun = run;
    lastTrailCycle = cycle;
    int n = Math.min(trailH.length, TRAIL_MAX - 1);
    double[] nh = Arrays.copyOfRange(trailH, trailH.length - n, trailH.length + 1);
    double[] nv = Arrays.copyOfRange(trailV, trailV.length - n, trailV.length + 1);
    nh[n] = h;
    nv[n] = v;
    trailH = nh;
    trailV = nv;
    return new Snapshot(s.domain, s.plan, s.terrain, s.state, nh, nv, run, s.plans,
        s.states, s.terrains, s.rejected);
  }

  // -------------------------------------------------------------- Swing thread

  /** Span of the view, m along x. */
  static final double SPAN_SIDE = 7.0, SPAN_TOP = 9.0;

  @Override
  protected void paintComponent(Graphics g0) {
    long t0 = System.nanoTime();
    super.paintComponent(g0);
    Graphics2D g = (Graphics2D) g0.create();
    try {
      paintSnapshot(g, snap);
    } catch (RuntimeException e) {
      // A message that slipped past the checks must not take lcm-spy down.
      g.setColor(Color.BLACK);
      g.drawString("cannot draw: " + e, 10, 20);
    } finally {
      g.dispose();
    }
    frames.incrementAndGet();
    long dt = System.nanoTime() - t0;
    raise(maxPaint, dt);
    sumPaint.addAndGet(dt);
  }

  private void paintSnapshot(Graphics2D g, Snapshot s) {
    int w = getWidth(), h = getHeight();
    g.setRenderingHint(RenderingHints.KEY_ANTIALIASING, RenderingHints.VALUE_ANTIALIAS_ON);
    double[] now = s.robot();
    if (now == null) {
      g.setColor(Color.BLACK);
      g.drawString("waiting for " + chPlan + " / " + chState + " ...", 10, 20);
      return;
    }
    boolean top = s.top();
    double scale = w / (top ? SPAN_TOP : SPAN_SIDE);
    double h0 = now[0] - 0.25 * w / scale;
    // From the side the body is drawn 45 % down (the text is above, the
    // ground a metre below); from above the robot is in the middle.
    double v0 = now[1] + (top ? 0.5 : 0.45) * h / scale;
    Frame f = new Frame(s, h0, v0, scale);
    drawGround(g, f, w, h);
    drawTrail(g, f);
    drawPlan(g, f, now);
    drawRobot(g, f, now);
    drawText(g, s, w);
    painted = f;
  }

  private void drawGround(Graphics2D g, Frame f, int w, int h) {
    terrain_t t = f.snap.terrain;
    if (t == null) return;
    boolean top = f.snap.top();
    for (int i = 0; i < t.n_platforms; i++) {
      Point2D a = f.toPixel(t.x0[i], t.z[i]), b = f.toPixel(t.x1[i], t.z[i]);
      if (b.getX() < 0 || a.getX() > w) continue;
      int x0 = (int) Math.round(a.getX()), x1 = (int) Math.round(b.getX());
      if (top) {
        // Ground seen from above: a light band where there is ground.
        g.setColor(new Color(226, 220, 205));
        g.fillRect(x0, 0, x1 - x0, h);
      } else {
        g.setColor(GROUND);
        int y = (int) Math.round(a.getY());
        g.fillRect(x0, y, x1 - x0, Math.max(0, h - y));
      }
    }
    drawBoxes(g, f, t);
  }

  /** Obstacles, if this terrain message has them (see the class comment). */
  private void drawBoxes(Graphics2D g, Frame f, terrain_t t) {
    double[] bx = doubles(t, "box_x"), by = doubles(t, "box_y"), yaw = doubles(t, "box_yaw"),
        hx = doubles(t, "box_hx"), hy = doubles(t, "box_hy");
    int n = integer(t, "n_boxes");
    if (bx == null || by == null || hx == null || hy == null || n <= 0) return;
    n = Math.min(n, Math.min(Math.min(bx.length, by.length), Math.min(hx.length, hy.length)));
    g.setColor(BOX);
    for (int i = 0; i < n; i++) {
      if (!finite(bx[i], by[i], hx[i], hy[i]) || hx[i] < 0 || hy[i] < 0) continue;
      double a = yaw != null && i < yaw.length && Double.isFinite(yaw[i]) ? yaw[i] : 0;
      if (f.snap.top()) {
        Point2D c = f.toPixel(bx[i], by[i]);
        AffineTransform at = new AffineTransform();
        at.translate(c.getX(), c.getY());
        at.rotate(-a); // v grows upwards, pixels downwards
        double sx = hx[i] * f.scale, sy = hy[i] * f.scale;
        g.fill(at.createTransformedShape(new java.awt.geom.Rectangle2D.Double(-sx, -sy, 2 * sx, 2 * sy)));
      }
    }
  }

  private static double[] doubles(Object o, String field) {
    try {
      Field fl = o.getClass().getField(field);
      Object v = fl.get(o);
      return v instanceof double[] ? (double[]) v : null;
    } catch (ReflectiveOperationException e) {
      return null;
    }
  }

  private static int integer(Object o, String field) {
    try {
      Object v = o.getClass().getField(field).get(o);
      return v instanceof Number ? ((Number) v).intValue() : -1;
    } catch (ReflectiveOperationException e) {
      return -1;
    }
  }

  private void drawTrail(Graphics2D g, Frame f) {
    double[] th = f.snap.trailH, tv = f.snap.trailV;
    if (th.length < 2) return;
    Path2D.Double path = new Path2D.Double();
    for (int i = 0; i < th.length; i++) {
      Point2D p = f.toPixel(th[i], tv[i]);
      if (i == 0) path.moveTo(p.getX(), p.getY());
      else path.lineTo(p.getX(), p.getY());
    }
    g.setColor(TRAIL);
    g.setStroke(new BasicStroke(2f));
    g.draw(path);
  }

  public static Color actionColor(int a) {
    return ACTION[((a % ACTION.length) + ACTION.length) % ACTION.length];
  }

  /** The view coordinates {h, v} of plan point k. */
  public static double[] point(planner_plan_t p, boolean top, int k) {
    return new double[] {p.px[k], top ? p.py[k] : p.pz[k]};
  }

  private void drawPlan(Graphics2D g, Frame f, double[] now) {
    planner_plan_t p = f.snap.plan;
    if (p == null || p.n_points == 0) return;
    boolean top = f.snap.top();
    g.setStroke(new BasicStroke(4f, BasicStroke.CAP_ROUND, BasicStroke.JOIN_ROUND));
    // The cycle running now (executing), then one segment per plan action.
    double[] prev = top ? new double[] {p.x, p.y} : new double[] {p.x, p.z};
    for (int k = 0; k < p.n_points; k++) {
      double[] q = point(p, top, k);
      int a = k == 0 ? p.executing : p.plan[k - 1];
      Point2D u = f.toPixel(prev[0], prev[1]), v = f.toPixel(q[0], q[1]);
      g.setColor(actionColor(a));
      g.draw(new java.awt.geom.Line2D.Double(u, v));
      prev = q;
    }
    for (int k = 0; k < p.n_points; k++) {
      double[] q = point(p, top, k);
      Point2D v = f.toPixel(q[0], q[1]);
      g.setColor(Color.WHITE);
      g.fill(new java.awt.geom.Ellipse2D.Double(v.getX() - 2.5, v.getY() - 2.5, 5, 5));
    }
    if (p.plan_falls) {
      // Where the best plan still falls: a black cross.
      double[] q = point(p, top, p.n_points - 1);
      Point2D v = f.toPixel(q[0], q[1]);
      g.setColor(Color.BLACK);
      g.setStroke(new BasicStroke(3f));
      g.drawLine((int) v.getX() - 7, (int) v.getY() - 7, (int) v.getX() + 7, (int) v.getY() + 7);
      g.drawLine((int) v.getX() - 7, (int) v.getY() + 7, (int) v.getX() + 7, (int) v.getY() - 7);
    }
  }

  private void drawRobot(Graphics2D g, Frame f, double[] now) {
    Point2D c = f.toPixel(now[0], now[1]);
    planner_plan_t p = f.snap.plan;
    g.setColor(ROBOT);
    g.setStroke(new BasicStroke(3f, BasicStroke.CAP_ROUND, BasicStroke.JOIN_ROUND));
    if (p != null) {
      // The legs: body to each foot (from above, the feet as dots).
      for (int l = 0; l < 2; l++) {
        Point2D ft = f.toPixel(p.foot_x[l], f.snap.top() ? p.foot_y[l] : p.foot_z[l]);
        if (f.snap.top()) g.fill(new java.awt.geom.Ellipse2D.Double(ft.getX() - 4, ft.getY() - 4, 8, 8));
        else g.draw(new java.awt.geom.Line2D.Double(c, ft));
      }
    } else if (!f.snap.top() && f.snap.state != null) {
      // No plan yet: a stroke from the body down to the ground under it.
      Point2D foot = f.toPixel(now[0], now[1] - f.snap.state.height);
      g.draw(new java.awt.geom.Line2D.Double(c, foot));
    }
    g.fill(new java.awt.geom.Ellipse2D.Double(c.getX() - 8, c.getY() - 8, 16, 16));
    if (f.snap.top() && p != null) {
      // The heading.
      g.setStroke(new BasicStroke(3f));
      g.drawLine((int) c.getX(), (int) c.getY(), (int) (c.getX() + 18 * Math.cos(p.yaw)),
          (int) (c.getY() - 18 * Math.sin(p.yaw)));
    }
  }

  static String actionName(planner_plan_t p, int a) {
    if (a < 0 || a >= p.n_actions || 16 * a >= p.action_names.length) return "#" + a;
    String s = name(p.action_names, 16 * a);
    return s.isEmpty() ? "#" + a : s;
  }

  private static final String[] PLANNERS = {"blind", "uct", "mcds", "sampling"};
  private static final String[] ENDS = {"budget", "deadline", "pool full", "exhausted"};

  private void drawText(Graphics2D g, Snapshot s, int w) {
    g.setFont(new Font(Font.SANS_SERIF, Font.PLAIN, 13));
    FontMetrics fm = g.getFontMetrics();
    planner_plan_t p = s.plan;
    String[] lines;
    if (p == null) {
      lines = new String[] {s.domain + ": no plan yet on " + chPlan};
    } else {
      String pl = p.planner >= 0 && p.planner < PLANNERS.length ? PLANNERS[p.planner] : "?";
      String end = p.end >= 0 && p.end < ENDS.length ? ENDS[p.end] : "?";
      String dl = p.deadline > 0
          ? String.format(Locale.ROOT, "deadline %s (%.0f of %.0f ms)", p.deadline_met ? "met" : "MISSED",
                1e3 * p.wall_seconds, 1e3 * p.deadline)
          : String.format(Locale.ROOT, "no deadline (%.0f ms)", 1e3 * p.wall_seconds);
      lines = new String[] {
        String.format(Locale.ROOT, "%s  %s  cycle %d  t %.1f s  x %.2f m", s.domain, pl, p.cycle, p.t, p.x),
        String.format(Locale.ROOT, "now %s, next %s; plan of %d, reward %.2f%s%s",
            actionName(p, p.executing), actionName(p, p.action), p.plan_len, p.best_reward,
            p.plan_falls ? ", falls" : "", p.plan_cut ? ", cut short" : ""),
        String.format(Locale.ROOT, "%d rollouts, %d fell; %.1f of %.1f sim s, ended by %s",
            p.rollouts, p.falls, p.sim_seconds, p.budget, end),
        dl,
      };
    }
    int lh = fm.getHeight(), tw = 0;
    for (String l : lines) tw = Math.max(tw, fm.stringWidth(l));
    g.setColor(new Color(255, 255, 255, 210));
    g.fillRect(6, 6, tw + 12, lh * lines.length + 8);
    g.setColor(Color.BLACK);
    for (int i = 0; i < lines.length; i++) g.drawString(lines[i], 12, 8 + fm.getAscent() + 2 + i * lh);
    // Legend: the actions of the table, in their colours.
    if (p != null) {
      int y = 8 + fm.getAscent(), lw = 0;
      for (int a = 0; a < p.n_actions; a++) lw = Math.max(lw, fm.stringWidth(actionName(p, a)));
      g.setColor(new Color(255, 255, 255, 210));
      g.fillRect(w - 34 - lw, 6, lw + 28, lh * p.n_actions + 8);
      for (int a = 0; a < p.n_actions; a++) {
        String n = actionName(p, a);
        int x = w - 12 - fm.stringWidth(n);
        g.setColor(actionColor(a));
        g.fillRect(x - 16, y - fm.getAscent() + 3, 11, 11);
        g.setColor(Color.BLACK);
        g.drawString(n, x, y);
        y += lh;
      }
    }
    String foot = String.format(Locale.ROOT, "%d plans, %d states, %d terrains, %d rejected; %d frames",
        s.plans, s.states, s.terrains, s.rejected, frames.get());
    g.setColor(new Color(255, 255, 255, 210));
    g.fillRect(6, getHeight() - 8 - lh, fm.stringWidth(foot) + 12, lh + 4);
    g.setColor(Color.DARK_GRAY);
    g.drawString(foot, 12, getHeight() - 10);
  }

}
