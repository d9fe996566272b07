/* test_report_params.c: a physical case and a three-case group -> parameter
 * tables with the right values, units and derived quantities (μα = 3/2,
 * K = ω2/ω1, |1 − K − σ2|), and the tables render into a page. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "fs.h"
#include "report_params.h"

/* The cell of table t in the row whose first cell is key, column col. */
static const char *cell(const report_table *t, const char *key, int col) {
  for (int i = 0; i < t->nrow; i++)
    if (strcmp(t->cells[i * t->ncol], key) == 0) return t->cells[i * t->ncol + col];
  return NULL;
}

static void physical_case(cp_case *c, double omega1_target) {
  case_defaults(c);
  c->physical = 1;
  c->given = CP_GIVEN_PHYSICAL;
  c->phys = (cp_physical){.M = 1.0, .m = 0.2, .l = 0.34, .g = 9.81, .b1 = 0.06, .b2 = 0.0007, .F = 0.1,
                          .Omega = 2.55};
  c->phys.k = omega1_target * omega1_target * 1.2;
  c->analysis.sigma2 = 0.003;
  snprintf(c->label, sizeof c->label, "ω1 = %g", omega1_target);
}

int main(void) {
  char err[512];
  char out[512];
  snprintf(out, sizeof out, "%s/test_report_params.%ld", CP_BINARY_DIR, (long)getpid());
  cp_report *r = report_begin(out, CP_SOURCE_DIR "/templates", err, sizeof err);
  CHECK_MSG(r != NULL, "%s", err);
  if (!r) CHECK_DONE();

  /* one physical case */
  cp_case c;
  physical_case(&c, 2.5);
  CHECK_MSG(case_derive(&c, err, sizeof err) == 0, "%s", err);
  report_case page;
  memset(&page, 0, sizeof page);
  CHECK_MSG(report_params_fill(r, &c, 1, &page, err, sizeof err) == 0, "%s", err);
  const report_table *ph = &page.params_physical, *dl = &page.params_dimless, *dv = &page.derived;
  CHECK(ph->ncol == 4 && dl->ncol == 3 && dv->ncol == 3);
  CHECK(cell(ph, "cart mass", 2) && strcmp(cell(ph, "cart mass", 2), "kg") == 0);
  CHECK(cell(ph, "cart mass", 3) && strcmp(cell(ph, "cart mass", 3), "1") == 0);
  CHECK(cell(ph, "cart frequency", 3) && strcmp(cell(ph, "cart frequency", 3), "2.5") == 0);
  CHECK(cell(dv, "μα", 2) && strcmp(cell(dv, "μα", 2), "1.5") == 0);
  char want[64];
  snprintf(want, sizeof want, "%.4g", c.phys.omega2 / c.phys.omega1);
  CHECK(cell(dl, "K", 2) && strcmp(cell(dl, "K", 2), want) == 0);
  snprintf(want, sizeof want, "%.4g", fabs(1.0 - c.par.K - 0.003));
  CHECK(cell(dv, "|1 − K − σ2|", 2) && strcmp(cell(dv, "|1 − K − σ2|", 2), want) == 0);
  CHECK(cell(dv, "linear frequencies", 2) && strstr(cell(dv, "linear frequencies", 2), "rad/s"));
  CHECK(page.nkey >= 3 && strcmp(page.key_params[0].key, "K") == 0);

  /* a group of three side by side, one column per case */
  cp_case g[3];
  double w[3] = {2.5, 2.7, 2.8};
  for (int i = 0; i < 3; i++) {
    physical_case(&g[i], w[i]);
    snprintf(g[i].sweep_key, sizeof g[i].sweep_key, "omega1");
    g[i].sweep_value = w[i];
    CHECK(case_derive(&g[i], err, sizeof err) == 0);
  }
  report_case gp;
  memset(&gp, 0, sizeof gp);
  CHECK_MSG(report_params_fill(r, g, 3, &gp, err, sizeof err) == 0, "%s", err);
  CHECK(gp.params_physical.ncol == 6 && gp.params_dimless.ncol == 5);
  CHECK(strcmp(gp.params_dimless.head[3], "ω1 = 2.7") == 0);
  CHECK(cell(&gp.params_physical, "cart frequency", 5) && strcmp(cell(&gp.params_physical, "cart frequency", 5), "2.8") == 0);
  CHECK(strcmp(gp.key_params[0].key, "omega1") == 0 && strcmp(gp.key_params[0].value, "2.5, 2.7, 2.8") == 0);

  /* a dimensionless case has no physical table */
  cp_case d;
  case_defaults(&d);
  d.physical = 0;
  d.par = (cp_params){.mu = 0.05, .alpha = 2.0, .K = 0.9, .c1 = 0.01, .c2 = 0.01, .f = 0.001, .p = 1.0};
  report_case dp;
  memset(&dp, 0, sizeof dp);
  CHECK(report_params_fill(r, &d, 1, &dp, err, sizeof err) == 0);
  CHECK(dp.params_physical.ncol == 0);
  CHECK(cell(&dp.derived, "μα", 2) && strcmp(cell(&dp.derived, "μα", 2), "0.1") == 0);
  CHECK(cell(&dp.derived, "1 − p²", 2) && strcmp(cell(&dp.derived, "1 − p²", 2), "0") == 0);

  /* the tables render */
  gp.name = "group";
  gp.title = "Fig. 2";
  CHECK_MSG(report_write_case(r, &gp, err, sizeof err) == 0, "%s", err);
  char path[1200], *html = NULL;
  size_t n;
  snprintf(path, sizeof path, "%s/group.html", report_staging_dir(r));
  CHECK(fs_read_all(path, &html, &n, err, sizeof err) == 0);
  CHECK_STR_CONTAINS(html, "<th scope=\"col\">ω1 = 2.8</th>");
  CHECK_STR_CONTAINS(html, "<td>μα</td>");
  free(html);
  report_destroy(r);
  CHECK(!fs_exists(out));
  CHECK_DONE();
}
