<adse_loop_tick>:
stmdb	sp!, {r4, r5, r6, r7, r8, r9, sl, fp, lr}
sub	sp, #36	@ 0x24
bl	<adse_hal_time_us>
ldr	r5, [pc, #840]	@ (<adse_loop_tick>)
mov	r8, r0
movw	r0, #6992	@ 0x1b50
mov	r7, r1
ldr	r3, [r5, r0]
ldr	r1, [pc, #832]	@ (<adse_loop_tick>)
adds	r3, #1
add.w	r6, r5, #4096	@ 0x1000
ldr	r2, [r1, #4]
str	r3, [r5, r0]
add.w	r3, r5, #7104	@ 0x1bc0
strd	r8, r7, [r3, #-8]
ldrb.w	r3, [r6, #3032]	@ 0xbd8
adc.w	r2, r2, #0
str	r2, [r1, #4]
cbnz	r3, <adse_loop_tick>
movs	r3, #241	@ 0xf1
vldr	s0, [pc, #800]	@ <adse_loop_tick>
ldr	r0, [pc, #800]	@ (<adse_loop_tick>)
strb.w	r3, [r6, #3008]	@ 0xbc0
bl	<command>
mvn.w	r7, #14
mov	r0, r7
add	sp, #36	@ 0x24
ldmia.w	sp!, {r4, r5, r6, r7, r8, r9, sl, fp, pc}
movs	r3, #0
add.w	sl, r5, #6400	@ 0x1900
strb.w	r3, [r5, #3668]	@ 0xe54
mov.w	r9, #16
sub.w	fp, sl, #456	@ 0x1c8
add.w	r4, r5, #7040	@ 0x1b80
movw	r1, #293	@ 0x125
mov	r0, sl
bl	<adse_hal_radio_recv>
ldrb.w	r3, [r5, #3668]	@ 0xe54
cmp	r3, #5
itt	ls
movls.w	r1, #288	@ 0x120
mlals	r3, r1, r3, r5
mov	r2, r0
ite	ls
addwls	r3, r3, #3672	@ 0xe58
movhi	r3, fp
cbz	r0, <adse_loop_tick>
ldrd	r1, r0, [r4, #-8]
adds	r1, #1
adc.w	r0, r0, #0
cmp.w	r2, #292	@ 0x124
strd	r1, r0, [r4, #-8]
beq.w	<adse_loop_tick>
ldrd	r3, r2, [r4]
adds	r3, #1
adc.w	r2, r2, #0
strd	r3, r2, [r4]
subs.w	r9, r9, #1
bne.n	<adse_loop_tick>
ldr	r1, [pc, #680]	@ (<adse_loop_tick>)
movs	r4, #0
sub.w	r0, r1, #708	@ 0x2c4
strb.w	r4, [r5, #3552]	@ 0xde0
strb.w	r4, [r5, #3568]	@ 0xdf0
bl	<adse_hal_camera_poll>
cbz	r0, <adse_loop_tick>
ldr.w	r2, [r6, #2892]	@ 0xb4c
ldr	r3, [pc, #660]	@ (<adse_loop_tick>)
strd	r2, r4, [r3]
ldrb.w	r2, [r6, #2200]	@ 0x898
cmp	r2, #6
bls.w	<adse_loop_tick>
ldr	r2, [pc, #648]	@ (<adse_loop_tick>)
ldrd	r3, r1, [r2, #-8]
adds	r3, #1
adc.w	r1, r1, #0
strd	r3, r1, [r2, #-8]
ldr	r0, [pc, #636]	@ (<adse_loop_tick>)
bl	<adse_hal_state_read>
cmp	r0, #0
beq.w	<adse_loop_tick>
addw	r3, r6, #2156	@ 0x86c
vldr	s0, [r3]
vldr	s15, [pc, #620]	@ <adse_loop_tick>
vabs.f32	s14, s0
vcmp.f32	s14, s15
add.w	r3, r6, #2160	@ 0x870
vmrs	APSR_nzcv, fpscr
vldr	s1, [r3]
bhi.w	<adse_loop_tick>
vldr	s14, [pc, #596]	@ <adse_loop_tick>
vabs.f32	s15, s1
vcmpe.f32	s15, s14
vmrs	APSR_nzcv, fpscr
bpl.w	<adse_loop_tick>
bl	<adse_sensor_att>
ldr	r0, [pc, #576]	@ (<adse_loop_tick>)
ldr	r4, [pc, #576]	@ (<adse_loop_tick>)
vstr	s0, [sp, #16]
add	r1, sp, #16
vstr	s1, [sp, #20]
vstr	s2, [sp, #24]
vstr	s3, [sp, #28]
bl	<adse_sensor_derotate_cs>
mov	r3, r4
vstmia	r3!, {s0}
vstr	s1, [r3]
addw	r3, r6, #2172	@ 0x87c
vldr	s13, [r3]
vldr	s14, [sp, #16]
vstr	s2, [r4, #8]
add.w	r3, r4, #2736	@ 0xab0
vldr	s15, [r3]
vmul.f32	s15, s15, s14
vldr	s14, [sp, #20]
vmla.f32	s15, s13, s14
add.w	r3, r4, #1864	@ 0x748
sub.w	r2, r4, #8
vldr	s13, [sp, #24]
vdiv.f32	s14, s15, s13
sub.w	r1, r4, #3536	@ 0xdd0
sub.w	r0, r4, #3360	@ 0xd20
strd	r8, r7, [r4, #-8]
vstr	s14, [r4, #12]
bl	<adse_agent_step>
cmp	r0, #0
mov	r7, r0
strb.w	r0, [r6, #3008]	@ 0xbc0
bge.w	<adse_loop_tick>
ldr.w	r3, [r4, #3480]	@ 0xd98
ldr.w	r2, [r4, #3484]	@ 0xd9c
vldr	s0, [pc, #416]	@ <adse_loop_tick>
ldr	r0, [pc, #416]	@ (<adse_loop_tick>)
adds	r3, #1
adc.w	r2, r2, #0
str.w	r3, [r4, #3480]	@ 0xd98
str.w	r2, [r4, #3484]	@ 0xd9c
bl	<command>
b.n	<adse_loop_tick>
mov	r0, r3
mov	r1, sl
str	r3, [sp, #12]
bl	<adse_msg_decode>
ldr	r3, [sp, #12]
cbz	r0, <adse_loop_tick>
ldr	r2, [pc, #416]	@ (<adse_loop_tick>)
ldrd	r3, r1, [r2, #-8]
adds	r3, #1
adc.w	r1, r1, #0
strd	r3, r1, [r2, #-8]
b.n	<adse_loop_tick>
ldr	r2, [pc, #400]	@ (<adse_loop_tick>)
strd	r8, r7, [sp]
subw	r1, r2, #3528	@ 0xdc8
subw	r0, r2, #3352	@ 0xd18
bl	<adse_agent_offer_msg>
cmn.w	r0, #10
bne.n	<adse_loop_tick>
ldr	r2, [pc, #344]	@ (<adse_loop_tick>)
b.n	<adse_loop_tick>
cmp	r0, #0
beq.w	<adse_loop_tick>
ldr	r2, [pc, #364]	@ (<adse_loop_tick>)
ldrd	r3, r1, [r2]
adds	r3, #1
adc.w	r1, r1, #0
strd	r3, r1, [r2]
b.n	<adse_loop_tick>
add.w	r1, r6, #2192	@ 0x890
vldr	s0, [r1]
vldr	s15, [pc, #320]	@ <adse_loop_tick>
vabs.f32	s14, s0
vcmp.f32	s14, s15
vmrs	APSR_nzcv, fpscr
bhi.w	<adse_loop_tick>
addw	r1, r6, #2196	@ 0x894
vldr	s1, [r1]
vldr	s15, [pc, #296]	@ <adse_loop_tick>
vabs.f32	s14, s1
vcmpe.f32	s14, s15
vmrs	APSR_nzcv, fpscr
bpl.w	<adse_loop_tick>
ldrd	sl, fp, [r3, #-792]	@ 0x318
movs	r1, #1
strb.w	r1, [r5, #3552]	@ 0xde0
sub.w	r1, r3, #3504	@ 0xdb0
strd	sl, fp, [r1, #-8]
strb.w	r2, [r5, #3568]	@ 0xdf0
bl	<adse_sensor_att>
mov	r9, r4
vstr	s0, [sp, #16]
vstr	s1, [sp, #20]
vstr	s2, [sp, #24]
vstr	s3, [sp, #28]
ldrb.w	r3, [r6, #2200]	@ 0x898
uxtb.w	r0, r9
cmp	r3, r0
bls.w	<adse_loop_tick>
add.w	r3, r6, r0, lsl #4
add.w	r4, r5, r0, lsl #4
add.w	r0, r0, #394	@ 0x18a
ldrb.w	r3, [r3, #2204]	@ 0x89c
strb.w	r3, [r4, #3572]	@ 0xdf4
add	r1, sp, #16
add.w	r0, r5, r0, lsl #4
bl	<adse_sensor_derotate_cs>
addw	r3, r4, #3576	@ 0xdf8
vstr	s0, [r3]
addw	r3, r4, #3580	@ 0xdfc
add.w	r4, r4, #3584	@ 0xe00
vstr	s1, [r3]
add.w	r9, r9, #1
vstr	s2, [r4]
b.n	<adse_loop_tick>
movw	r0, #7024	@ 0x1b70
ldr	r1, [pc, #176]	@ (<adse_loop_tick>)
ldr	r3, [r5, r0]
ldr	r2, [r1, #4]
adds	r3, #1
adc.w	r2, r2, #0
str	r3, [r5, r0]
str	r2, [r1, #4]
b.n	<adse_loop_tick>
add.w	r4, r4, #3472	@ 0xd90
bne.n	<adse_loop_tick>
ldrd	r3, r2, [r4, #-8]
adds	r3, #1
adc.w	r2, r2, #0
strd	r3, r2, [r4, #-8]
add.w	r3, r6, #1304	@ 0x518
ldr	r4, [pc, #136]	@ (<adse_loop_tick>)
ldr	r3, [r3, #0]
str	r3, [sp, #16]
addw	r3, r6, #1308	@ 0x51c
addw	r6, r6, #1316	@ 0x524
ldr	r3, [r3, #0]
vldr	s0, [r6]
str	r3, [sp, #20]
add	r0, sp, #16
ldr	r3, [r4, #0]
str	r3, [sp, #24]
bl	<command>
mov.w	r1, #292	@ 0x124
add.w	r2, r4, #8
addw	r0, r4, #1285	@ 0x505
bl	<adse_msg_encode>
cmp.w	r0, #292	@ 0x124
mov	r1, r0
beq.n	<adse_loop_tick>
movw	r0, #7088	@ 0x1bb0
ldr	r1, [pc, #40]	@ (<adse_loop_tick>)
ldr	r3, [r5, r0]
ldr	r2, [r1, #4]
adds	r3, #1
adc.w	r2, r2, #0
str	r3, [r5, r0]
str	r2, [r1, #4]
b.n	<adse_loop_tick>
nop
.word	0x200001f0
.word	0x20001d40
.word	0x00000000
.word	0x08006698
.word	0x20001d3c
.word	0x20001d90
.word	0x20001da0
.word	0x20001a48
.word	0x7f7fffff
.word	0x3fb2b021
.word	0x20001a50
.word	0x20000fc0
.word	0x20001d80
.word	0x20000fb8
.word	0x20001d60
.word	0x20001710
ldrd	r3, r2, [r4]
adds	r3, #1
adc.w	r2, r2, #0
strd	r3, r2, [r4]
b.n	<adse_loop_tick>
addw	r0, r4, #1285	@ 0x505
bl	<adse_hal_radio_send>
cmp	r0, #0
bne.n	<adse_loop_tick>
b.n	<adse_loop_tick>
nop

