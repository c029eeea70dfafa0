/* issue 23 findings on the old core (148cf42): the scenarios of test_fw_ground without the arming input */
#include "fw_harness.h"
#include <stdio.h>
#include <math.h>
static double T(fw_sim *s, uint32_t t0){ return (s->in.now_ms - t0)/1000.0; }
static void ramp(fw_sim *s, double a, double r){ double st=r*s->gps_period_ms/1000.0; while(fabs(s->alt_m-a)>1e-9){ if(s->alt_m<a) s->alt_m = s->alt_m+st<a? s->alt_m+st : a; else s->alt_m = s->alt_m-st>a? s->alt_m-st:a; fw_sim_run(s,s->gps_period_ms);} }
static double takeoff(fw_sim *s, uint32_t per){ double g; fw_sim_init(s,1000); s->gps_on=1; s->gps_period_ms=per; fw_sim_run(s,13000); g=s->alt_m; fw_sim_arm_by_throw(s); s->speed_mps=12; ramp(s,g+100,5); fw_sim_run(s,5000); return g;}
int main(void){ fw_sim s; double g; uint32_t t0; int i; rec_params p; rec_keep k;
 /* hill landing then unplug */
 g=takeoff(&s,1000); ramp(&s,g+15,3); s.speed_mps=0.2; fw_sim_run(&s,60000); printf("hill: state after 60 s on the ground: %s\n", rec_state_name(s.st.state));
 t0=s.in.now_ms; s.batt_v=0; while(!s.relay_seen && T(&s,t0)<20) fw_sim_step(&s); printf("hill + unplug: relay %s at +%.2f s (%s)\n", s.relay_seen?"ON":"off", T(&s,t0), rec_trigger_name(&s.st));
 /* GPS lost at touchdown then unplug */
 g=takeoff(&s,1000); ramp(&s,g,3); s.speed_mps=0.2; s.gps_on=0; t0=s.in.now_ms; fw_sim_run(&s,4000); s.batt_v=0; while(!s.relay_seen && T(&s,t0)<30) fw_sim_step(&s); printf("GPS lost at touchdown, unplug at +4 s: relay %s at +%.2f s (%s)\n", s.relay_seen?"ON":"off", T(&s,t0), rec_trigger_name(&s.st));
 /* -25 m step in cruise */
 g=takeoff(&s,1000); ramp(&s,g+60,5); fw_sim_run(&s,10000); t0=s.in.now_ms; s.alt_m-=25; while(!s.relay_seen && T(&s,t0)<20) fw_sim_step(&s); printf("-25 m step at 60 m: relay %s at +%.2f s (%s)\n", s.relay_seen?"ON":"off", T(&s,t0), rec_trigger_name(&s.st));
 /* 10 m/s sink, 1 Hz, one lost GGA at +2 s */
 for(int drop=0; drop<2; drop++){ double a0; int dd=0; g=takeoff(&s,1000); ramp(&s,g+115,5); fw_sim_run(&s,10000); s.p.tumble_rate_dps=0; t0=s.in.now_ms; a0=s.alt_m;
  while(!s.relay_seen && T(&s,t0)<15){ double t=T(&s,t0); s.alt_m=a0-10*t; if(drop&&!dd&&t>=2&&s.in.now_ms==s.gps_next_ms){s.gps_next_ms+=1000;dd=1;} fw_sim_step(&s);} printf("10 m/s sink at 1 Hz%s: relay at +%.2f s (%s)\n", drop?", one GGA lost":"", T(&s,t0), rec_trigger_name(&s.st)); }
 /* sink exactly at threshold 7.5 m/s */
 { double a0; g=takeoff(&s,1000); ramp(&s,g+115,5); fw_sim_run(&s,10000); s.p.tumble_rate_dps=0; t0=s.in.now_ms; a0=s.alt_m; while(!s.relay_seen && T(&s,t0)<12){ s.alt_m=a0-7.5*T(&s,t0); fw_sim_step(&s);} printf("7.5 m/s sink: relay %s\n", s.relay_seen?"ON":"off"); }
 /* parameter sets */
 rec_params_default(&p); p.ff_thresh_mg=800; p.ff_hyst_mg=300; printf("ff 800+300 validate: %d (-1 = accepted)\n", rec_params_validate(&p));
 rec_params_default(&p); p.batt_cells=6; printf("batt_cells 6 validate: %d\n", rec_params_validate(&p));
 rec_params_default(&p); p.rc_fs_us=1000; printf("rc_fs_us 1000 validate: %d\n", rec_params_validate(&p));
 rec_params_default(&p); p.geo_radius_m=30; printf("geo_radius 30 validate: %d\n", rec_params_validate(&p));
 /* pack plugged in after boot: arms */
 fw_sim_boot_pack(&s,1000,-1,0.0); s.batt_v=11.1; fw_sim_arm_by_throw(&s); printf("pack after boot: %s, cells %d, faults 0x%02x\n", rec_state_name(s.st.state), s.st.cells, s.st.faults);
 /* reset without flags */
 takeoff(&s,1000); rec_keep_save(&s.st,&k); printf("restore with MCUSR = 0: %d (1 = flight state restored)\n", fw_sim_restore(&s,&k,0,0,0));
 /* keep sum coverage: flip sink byte */
 (void)i; return 0; }
