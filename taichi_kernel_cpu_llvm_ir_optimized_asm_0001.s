	.text
	.file	"kernel"
	.globl	lanes_c84_0_kernel_0_serial
	.p2align	4, 0x90
	.type	lanes_c84_0_kernel_0_serial,@function
lanes_c84_0_kernel_0_serial:
	movq	(%rdi), %rax
	movq	8(%rdi), %rsi
	movl	4(%rax), %eax
	leal	3(%rax), %edx
	testl	%eax, %eax
	cmovnsl	%eax, %edx
	sets	%cl
	movl	%edx, %edi
	sarl	$2, %edi
	andl	$-4, %edx
	cmpl	%eax, %edx
	setne	%al
	andb	%cl, %al
	movzbl	%al, %eax
	subl	%eax, %edi
	movq	32872(%rsi), %rax
	movl	%edi, (%rax)
	retq
.Lfunc_end0:
	.size	lanes_c84_0_kernel_0_serial, .Lfunc_end0-lanes_c84_0_kernel_0_serial

	.section	.rodata.cst16,"aM",@progbits,16
	.p2align	4
.LCPI1_0:
	.long	0
	.long	1
	.long	1
	.long	1
	.text
	.globl	lanes_c84_0_kernel_1_range_for
	.p2align	4, 0x90
	.type	lanes_c84_0_kernel_1_range_for,@function
lanes_c84_0_kernel_1_range_for:
	subq	$56, %rsp
	movq	%rdi, (%rsp)
	movq	$0, 8(%rsp)
	movq	$1, 32(%rsp)
	leaq	function_body(%rip), %rax
	movq	%rax, 16(%rsp)
	movq	$0, 24(%rsp)
	vmovaps	.LCPI1_0(%rip), %xmm0
	vmovups	%xmm0, 40(%rsp)
	movq	8(%rdi), %rax
	movq	8280(%rax), %rdi
	leaq	cpu_parallel_range_for_task(%rip), %r8
	movq	%rsp, %rcx
	movl	$1, %esi
	movl	$1, %edx
	callq	*8288(%rax)
	addq	$56, %rsp
	retq
.Lfunc_end1:
	.size	lanes_c84_0_kernel_1_range_for, .Lfunc_end1-lanes_c84_0_kernel_1_range_for

	.section	.rodata.cst8,"aM",@progbits,8
	.p2align	3
.LCPI2_0:
	.quad	0x8000000000000000
.LCPI2_1:
	.quad	0x01a56e1fc2f8f359
	.text
	.p2align	4, 0x90
	.type	function_body,@function
function_body:
	pushq	%rbp
	pushq	%r15
	pushq	%r14
	pushq	%r13
	pushq	%r12
	pushq	%rbx
	subq	$2520, %rsp
	movq	%rdi, -128(%rsp)
	movq	8(%rdi), %rax
	movq	32872(%rax), %rax
	movl	(%rax), %ecx
	cmpl	$513, %ecx
	movl	$512, %eax
	cmovgel	%ecx, %eax
	imull	%eax, %edx
	addl	%edx, %eax
	cmpl	%eax, %ecx
	cmovll	%ecx, %eax
	cmpl	%eax, %edx
	jge	.LBB2_18
	movq	-128(%rsp), %rcx
	movq	(%rcx), %rcx
	movq	%rcx, -120(%rsp)
	movslq	%edx, %rsi
	cltq
	movq	%rax, -16(%rsp)
	vmovddup	.LCPI2_0(%rip), %xmm0
	vmovapd	%xmm0, 896(%rsp)
	jmp	.LBB2_2
	.p2align	4, 0x90
.LBB2_3:
	vxorpd	%xmm5, %xmm5, %xmm5
	vxorpd	%xmm6, %xmm6, %xmm6
	vxorpd	%xmm22, %xmm22, %xmm22
	vxorpd	%xmm15, %xmm15, %xmm15
	vxorpd	%xmm26, %xmm26, %xmm26
	vxorpd	%xmm24, %xmm24, %xmm24
	vxorpd	%xmm29, %xmm29, %xmm29
	vxorpd	%xmm18, %xmm18, %xmm18
	vxorpd	%xmm7, %xmm7, %xmm7
	vxorpd	%xmm4, %xmm4, %xmm4
	vxorpd	%xmm19, %xmm19, %xmm19
	vxorpd	%xmm0, %xmm0, %xmm0
.LBB2_17:
	movq	-120(%rsp), %rdi
	movq	88(%rdi), %rax
	movq	8(%rsp), %rdx
	vmovsd	%xmm5, (%rax,%rdx,8)
	movq	88(%rdi), %rax
	movl	84(%rdi), %ecx
	addl	%edx, %ecx
	movslq	%ecx, %rcx
	vmovsd	%xmm26, (%rax,%rcx,8)
	movq	88(%rdi), %rax
	movl	84(%rdi), %ecx
	leal	(%rdx,%rcx,2), %ecx
	movslq	%ecx, %rcx
	vmovsd	%xmm7, (%rax,%rcx,8)
	movq	88(%rdi), %rax
	vmovsd	%xmm6, 8(%rax,%rdx,8)
	movq	88(%rdi), %rax
	movq	-8(%rsp), %rsi
	movl	%esi, %ecx
	addl	84(%rdi), %ecx
	movslq	%ecx, %rcx
	vmovsd	%xmm24, (%rax,%rcx,8)
	movq	88(%rdi), %rax
	movl	84(%rdi), %ecx
	leal	(%rsi,%rcx,2), %ecx
	movslq	%ecx, %rcx
	vmovsd	%xmm4, (%rax,%rcx,8)
	movq	88(%rdi), %rax
	vmovsd	%xmm22, 16(%rax,%rdx,8)
	movq	88(%rdi), %rax
	movq	(%rsp), %rsi
	movl	%esi, %ecx
	addl	84(%rdi), %ecx
	movslq	%ecx, %rcx
	vmovsd	%xmm29, (%rax,%rcx,8)
	movq	88(%rdi), %rax
	movl	84(%rdi), %ecx
	leal	(%rsi,%rcx,2), %ecx
	movslq	%ecx, %rcx
	vmovsd	%xmm19, (%rax,%rcx,8)
	movq	88(%rdi), %rax
	vmovsd	%xmm15, 24(%rax,%rdx,8)
	movq	16(%rsp), %rdx
	movl	%edx, %eax
	addl	84(%rdi), %eax
	movq	88(%rdi), %rcx
	cltq
	vmovsd	%xmm18, (%rcx,%rax,8)
	movq	88(%rdi), %rax
	movl	84(%rdi), %ecx
	leal	(%rdx,%rcx,2), %ecx
	movslq	%ecx, %rcx
	vmovsd	%xmm0, (%rax,%rcx,8)
	movq	24(%rsp), %rsi
	incq	%rsi
	cmpq	-16(%rsp), %rsi
	je	.LBB2_18
.LBB2_2:
	leal	(,%rsi,4), %eax
	movslq	%eax, %rdi
	leal	1(,%rsi,4), %eax
	movq	%rax, -8(%rsp)
	leal	2(,%rsi,4), %eax
	movq	%rax, (%rsp)
	leal	3(,%rsi,4), %eax
	movq	%rax, 16(%rsp)
	movq	-128(%rsp), %rax
	movq	(%rax), %rax
	movl	20(%rax), %r12d
	testl	%r12d, %r12d
	movq	%rsi, 24(%rsp)
	movq	%rdi, 8(%rsp)
	jle	.LBB2_3
	movq	-120(%rsp), %rbp
	movq	8(%rbp), %rax
	movl	4(%rbp), %ecx
	vmovsd	(%rax,%rdi,8), %xmm3
	vmovsd	8(%rax,%rdi,8), %xmm21
	vmovsd	16(%rax,%rdi,8), %xmm17
	vmovsd	24(%rax,%rdi,8), %xmm12
	leal	(%rcx,%rsi,4), %edx
	movslq	%edx, %rdx
	vmovsd	(%rax,%rdx,8), %xmm1
	leal	1(%rcx,%rsi,4), %edx
	movslq	%edx, %rdx
	vmovsd	(%rax,%rdx,8), %xmm20
	leal	2(%rcx,%rsi,4), %edx
	movslq	%edx, %rdx
	vmovsd	(%rax,%rdx,8), %xmm27
	leal	3(%rcx,%rsi,4), %edx
	movslq	%edx, %rdx
	vmovsd	(%rax,%rdx,8), %xmm25
	leal	(%rdi,%rcx,2), %edx
	movslq	%edx, %rdx
	vmovsd	(%rax,%rdx,8), %xmm13
	leal	1(%rdi,%rcx,2), %edx
	movslq	%edx, %rdx
	vmovsd	(%rax,%rdx,8), %xmm14
	leal	2(%rdi,%rcx,2), %edx
	movslq	%edx, %rdx
	vmovsd	(%rax,%rdx,8), %xmm31
	leal	3(%rdi,%rcx,2), %ecx
	movslq	%ecx, %rcx
	vmovsd	(%rax,%rcx,8), %xmm16
	vmovapd	896(%rsp), %xmm0
	vxorpd	%xmm0, %xmm1, %xmm8
	vxorpd	%xmm0, %xmm20, %xmm9
	vxorpd	%xmm0, %xmm27, %xmm10
	vxorpd	%xmm0, %xmm25, %xmm11
	movq	24(%rbp), %r13
	movl	20(%rbp), %ecx
	leal	(%rcx,%rcx), %ebx
	movq	40(%rbp), %r11
	movl	36(%rbp), %r10d
	leal	(%r10,%r10), %eax
	movq	56(%rbp), %r15
	movq	72(%rbp), %r9
	vxorpd	%xmm0, %xmm0, %xmm0
	cmpl	$4, %r12d
	vmovapd	%xmm3, 144(%rsp)
	vmovapd	%xmm21, 128(%rsp)
	vmovapd	%xmm17, 112(%rsp)
	vmovapd	%xmm12, 96(%rsp)
	vmovapd	%xmm13, 80(%rsp)
	vmovapd	%xmm14, 64(%rsp)
	vmovapd	%xmm31, 48(%rsp)
	vmovapd	%xmm16, 32(%rsp)
	jae	.LBB2_6
	xorl	%esi, %esi
	vxorpd	%xmm19, %xmm19, %xmm19
	vxorpd	%xmm4, %xmm4, %xmm4
	vxorpd	%xmm7, %xmm7, %xmm7
	vxorpd	%xmm18, %xmm18, %xmm18
	vxorpd	%xmm29, %xmm29, %xmm29
	vxorpd	%xmm24, %xmm24, %xmm24
	vxorpd	%xmm26, %xmm26, %xmm26
	vxorpd	%xmm15, %xmm15, %xmm15
	vxorpd	%xmm22, %xmm22, %xmm22
	vxorpd	%xmm6, %xmm6, %xmm6
	vxorpd	%xmm5, %xmm5, %xmm5
	jmp	.LBB2_15
	.p2align	4, 0x90
.LBB2_6:
	movq	%rax, %rdi
	leaq	-1(%r12), %rax
	leal	(%rdi,%rax), %edx
	movq	%rdi, %r14
	cmpl	%edi, %edx
	jl	.LBB2_7
	leal	(%r10,%rax), %edx
	cmpl	%r10d, %edx
	jl	.LBB2_7
	leal	(%rcx,%rax), %edx
	cmpl	%ecx, %edx
	jl	.LBB2_7
	leal	(%rbx,%rax), %edx
	cmpl	%ebx, %edx
	jl	.LBB2_7
	shrq	$32, %rax
	movl	$0, %esi
	vxorpd	%xmm19, %xmm19, %xmm19
	vxorpd	%xmm4, %xmm4, %xmm4
	vxorpd	%xmm7, %xmm7, %xmm7
	vxorpd	%xmm18, %xmm18, %xmm18
	vxorpd	%xmm29, %xmm29, %xmm29
	vxorpd	%xmm24, %xmm24, %xmm24
	vxorpd	%xmm26, %xmm26, %xmm26
	vxorpd	%xmm15, %xmm15, %xmm15
	vxorpd	%xmm22, %xmm22, %xmm22
	vxorpd	%xmm6, %xmm6, %xmm6
	vxorpd	%xmm5, %xmm5, %xmm5
	movq	%r14, %rax
	jne	.LBB2_15
	movl	%r12d, %esi
	andl	$-4, %esi
	vbroadcastsd	%xmm3, %ymm0
	vmovupd	%ymm0, 1616(%rsp)
	vbroadcastsd	%xmm21, %ymm0
	vmovupd	%ymm0, 1584(%rsp)
	vbroadcastsd	%xmm17, %ymm0
	vmovupd	%ymm0, 1552(%rsp)
	vbroadcastsd	%xmm12, %ymm0
	vmovupd	%ymm0, 1520(%rsp)
	vmovapd	%xmm1, 880(%rsp)
	vbroadcastsd	%xmm1, %ymm0
	vmovupd	%ymm0, 1488(%rsp)
	vmovapd	%xmm20, 864(%rsp)
	vbroadcastsd	%xmm20, %ymm0
	vmovupd	%ymm0, 1456(%rsp)
	vmovapd	%xmm27, 848(%rsp)
	vbroadcastsd	%xmm27, %ymm0
	vmovupd	%ymm0, 1424(%rsp)
	vmovapd	%xmm25, 832(%rsp)
	vbroadcastsd	%xmm25, %ymm0
	vmovupd	%ymm0, 1392(%rsp)
	vbroadcastsd	%xmm13, %ymm0
	vmovupd	%ymm0, 1360(%rsp)
	vbroadcastsd	%xmm14, %ymm0
	vmovupd	%ymm0, 1328(%rsp)
	vbroadcastsd	%xmm31, %ymm0
	vmovupd	%ymm0, 1296(%rsp)
	vbroadcastsd	%xmm16, %ymm0
	vmovupd	%ymm0, 1264(%rsp)
	vmovapd	%xmm8, 816(%rsp)
	vbroadcastsd	%xmm8, %ymm0
	vmovupd	%ymm0, 1232(%rsp)
	vmovapd	%xmm9, 800(%rsp)
	vbroadcastsd	%xmm9, %ymm0
	vmovupd	%ymm0, 1200(%rsp)
	vmovapd	%xmm10, 784(%rsp)
	vbroadcastsd	%xmm10, %ymm0
	vmovupd	%ymm0, 1168(%rsp)
	vmovapd	%xmm11, 768(%rsp)
	vbroadcastsd	%xmm11, %ymm0
	vmovupd	%ymm0, 1136(%rsp)
	movq	%rax, %rdx
	movl	%ebx, %eax
	movl	%edx, %edx
	vxorpd	%xmm0, %xmm0, %xmm0
	vmovupd	%ymm0, 944(%rsp)
	movl	$0, %r8d
	vxorpd	%xmm0, %xmm0, %xmm0
	vmovupd	%ymm0, 1040(%rsp)
	vxorpd	%xmm0, %xmm0, %xmm0
	vmovupd	%ymm0, 1008(%rsp)
	vxorpd	%xmm0, %xmm0, %xmm0
	vmovupd	%ymm0, 1072(%rsp)
	vxorpd	%xmm7, %xmm7, %xmm7
	vxorpd	%xmm8, %xmm8, %xmm8
	vxorpd	%xmm9, %xmm9, %xmm9
	vxorpd	%xmm10, %xmm10, %xmm10
	vxorpd	%xmm0, %xmm0, %xmm0
	vmovupd	%ymm0, -112(%rsp)
	vxorpd	%xmm0, %xmm0, %xmm0
	vmovupd	%ymm0, 976(%rsp)
	vxorpd	%xmm0, %xmm0, %xmm0
	vmovupd	%ymm0, -48(%rsp)
	vxorpd	%xmm0, %xmm0, %xmm0
	vmovupd	%ymm0, -80(%rsp)
	.p2align	4, 0x90
.LBB2_13:
	vmovupd	%ymm10, 2416(%rsp)
	vmovupd	%ymm9, 2448(%rsp)
	vmovupd	%ymm8, 2480(%rsp)
	vmovupd	%ymm7, 416(%rsp)
	vmovupd	(%r13,%r8,8), %ymm2
	leal	(%rcx,%r8), %ebp
	movslq	%ebp, %rbp
	leal	(%rax,%r8), %edi
	movslq	%edi, %rdi
	vmovupd	(%r13,%rdi,8), %ymm3
	vmovupd	(%r11,%r8,8), %ymm5
	leal	(%r10,%r8), %edi
	movslq	%edi, %rdi
	vmovupd	(%r13,%rbp,8), %ymm27
	vmovupd	(%r11,%rdi,8), %ymm1
	leal	(%rdx,%r8), %edi
	movslq	%edi, %rdi
	vmovupd	(%r11,%rdi,8), %ymm7
	vmovupd	1616(%rsp), %ymm8
	vsubpd	%ymm2, %ymm8, %ymm14
	vmovupd	1584(%rsp), %ymm9
	vsubpd	%ymm2, %ymm9, %ymm16
	vmovupd	1552(%rsp), %ymm0
	vsubpd	%ymm2, %ymm0, %ymm19
	vmovupd	1520(%rsp), %ymm10
	vsubpd	%ymm2, %ymm10, %ymm21
	vmovupd	%ymm21, 160(%rsp)
	vmovupd	1360(%rsp), %ymm11
	vsubpd	%ymm3, %ymm11, %ymm6
	vmovupd	1328(%rsp), %ymm12
	vsubpd	%ymm3, %ymm12, %ymm23
	vmovupd	1296(%rsp), %ymm13
	vsubpd	%ymm3, %ymm13, %ymm31
	vsubpd	%ymm5, %ymm8, %ymm8
	vsubpd	%ymm5, %ymm9, %ymm29
	vsubpd	%ymm5, %ymm0, %ymm9
	vmovupd	1264(%rsp), %ymm0
	vsubpd	%ymm3, %ymm0, %ymm17
	vmovupd	%ymm17, 1840(%rsp)
	vsubpd	%ymm5, %ymm10, %ymm30
	vsubpd	%ymm7, %ymm11, %ymm15
	vsubpd	%ymm7, %ymm12, %ymm12
	vsubpd	%ymm7, %ymm13, %ymm11
	vsubpd	%ymm2, %ymm5, %ymm2
	vsubpd	%ymm7, %ymm0, %ymm22
	vsubpd	%ymm27, %ymm1, %ymm10
	vsubpd	%ymm3, %ymm7, %ymm3
	vmulpd	%ymm2, %ymm2, %ymm25
	vmulpd	%ymm2, %ymm14, %ymm5
	vmulpd	%ymm16, %ymm2, %ymm0
	vfmadd231pd	%ymm10, %ymm10, %ymm25
	vfmadd231pd	%ymm6, %ymm3, %ymm5
	vmovapd	%ymm5, %ymm28
	vmovupd	%ymm5, 2320(%rsp)
	vfmadd231pd	%ymm23, %ymm3, %ymm0
	vmovapd	%ymm0, %ymm24
	vmovupd	%ymm0, 2096(%rsp)
	vmulpd	%ymm19, %ymm2, %ymm20
	vfmadd231pd	%ymm31, %ymm3, %ymm20
	vmovupd	%ymm20, 1968(%rsp)
	vmulpd	%ymm21, %ymm2, %ymm0
	vfmadd231pd	%ymm17, %ymm3, %ymm0
	vmovupd	%ymm0, 736(%rsp)
	vmulpd	%ymm2, %ymm8, %ymm5
	vmulpd	%ymm29, %ymm2, %ymm13
	vmulpd	%ymm2, %ymm9, %ymm7
	vmulpd	%ymm30, %ymm2, %ymm0
	vmovupd	%ymm15, 576(%rsp)
	vfmadd231pd	%ymm15, %ymm3, %ymm5
	vmovapd	%ymm5, %ymm4
	vmovupd	%ymm5, 2352(%rsp)
	vfmadd231pd	%ymm3, %ymm3, %ymm25
	vfmadd231pd	%ymm12, %ymm3, %ymm13
	vmovupd	%ymm13, 2256(%rsp)
	vfmadd231pd	%ymm11, %ymm3, %ymm7
	vmovapd	%ymm7, %ymm2
	vmovupd	%ymm7, 2064(%rsp)
	vfmadd231pd	%ymm3, %ymm22, %ymm0
	vmovapd	%ymm22, %ymm17
	vmovupd	%ymm0, 704(%rsp)
	vmovupd	1488(%rsp), %ymm0
	vsubpd	%ymm27, %ymm0, %ymm3
	vsubpd	%ymm1, %ymm0, %ymm5
	vmovupd	%ymm6, 512(%rsp)
	vmulpd	%ymm6, %ymm5, %ymm0
	vfmsub231pd	%ymm3, %ymm15, %ymm0
	vmovupd	%ymm0, 192(%rsp)
	vmovapd	%ymm8, %ymm0
	vmovupd	%ymm8, 672(%rsp)
	vmulpd	%ymm3, %ymm8, %ymm7
	vmovupd	%ymm14, 640(%rsp)
	vfmsub231pd	%ymm14, %ymm5, %ymm7
	vmovupd	%ymm7, 256(%rsp)
	vmulpd	%ymm14, %ymm14, %ymm7
	vfmadd231pd	%ymm6, %ymm6, %ymm7
	vmovupd	%ymm7, 2224(%rsp)
	vmovapd	%ymm3, %ymm8
	vfmadd213pd	%ymm7, %ymm3, %ymm8
	vmovupd	(%r9,%r8,8), %ymm26
	vaddpd	%ymm26, %ymm8, %ymm8
	vmulpd	%ymm0, %ymm0, %ymm6
	vfmadd231pd	%ymm15, %ymm15, %ymm6
	vmovupd	%ymm6, 2384(%rsp)
	vsqrtpd	%ymm8, %ymm15
	vmovapd	%ymm5, %ymm8
	vfmadd213pd	%ymm6, %ymm5, %ymm8
	vaddpd	%ymm26, %ymm8, %ymm8
	vsqrtpd	%ymm8, %ymm21
	vfmadd213pd	%ymm28, %ymm10, %ymm3
	vfmadd213pd	%ymm4, %ymm10, %ymm5
	vmulpd	%ymm5, %ymm15, %ymm14
	vfmsub231pd	%ymm3, %ymm21, %ymm14
	vmovupd	1456(%rsp), %ymm0
	vsubpd	%ymm27, %ymm0, %ymm3
	vsubpd	%ymm1, %ymm0, %ymm5
	vmovupd	%ymm23, 448(%rsp)
	vmulpd	%ymm23, %ymm5, %ymm0
	vmovapd	%ymm12, %ymm4
	vfmsub231pd	%ymm3, %ymm12, %ymm0
	vmovupd	%ymm0, 288(%rsp)
	vmulpd	%ymm3, %ymm29, %ymm0
	vmovupd	%ymm16, 480(%rsp)
	vfmsub231pd	%ymm16, %ymm5, %ymm0
	vmovupd	%ymm0, 224(%rsp)
	vmulpd	%ymm16, %ymm16, %ymm7
	vfmadd231pd	%ymm23, %ymm23, %ymm7
	vmovapd	%ymm3, %ymm8
	vfmadd213pd	%ymm7, %ymm3, %ymm8
	vaddpd	%ymm26, %ymm8, %ymm8
	vsqrtpd	%ymm8, %ymm23
	vmulpd	%ymm29, %ymm29, %ymm28
	vmovupd	%ymm29, 1872(%rsp)
	vfmadd231pd	%ymm12, %ymm12, %ymm28
	vmovupd	%ymm12, 1680(%rsp)
	vmovapd	%ymm5, %ymm8
	vfmadd213pd	%ymm28, %ymm5, %ymm8
	vaddpd	%ymm26, %ymm8, %ymm8
	vfmadd213pd	%ymm24, %ymm10, %ymm3
	vsqrtpd	%ymm8, %ymm24
	vfmadd213pd	%ymm13, %ymm10, %ymm5
	vmulpd	%ymm5, %ymm23, %ymm16
	vfmsub231pd	%ymm3, %ymm24, %ymm16
	vmovupd	1424(%rsp), %ymm0
	vmovapd	%ymm27, %ymm6
	vmovupd	%ymm27, 1744(%rsp)
	vsubpd	%ymm27, %ymm0, %ymm3
	vmovupd	%ymm1, 1808(%rsp)
	vsubpd	%ymm1, %ymm0, %ymm13
	vmovupd	%ymm31, 1712(%rsp)
	vmulpd	%ymm31, %ymm13, %ymm0
	vmovupd	%ymm11, 1104(%rsp)
	vfmsub231pd	%ymm3, %ymm11, %ymm0
	vmovupd	%ymm0, 352(%rsp)
	vmovupd	%ymm9, 608(%rsp)
	vmulpd	%ymm3, %ymm9, %ymm0
	vmovupd	%ymm19, 544(%rsp)
	vfmsub231pd	%ymm19, %ymm13, %ymm0
	vmovupd	%ymm0, 320(%rsp)
	vmulpd	%ymm19, %ymm19, %ymm8
	vfmadd231pd	%ymm31, %ymm31, %ymm8
	vmovapd	%ymm3, %ymm5
	vfmadd213pd	%ymm8, %ymm3, %ymm5
	vaddpd	%ymm26, %ymm5, %ymm19
	vmulpd	%ymm9, %ymm9, %ymm22
	vfmadd231pd	%ymm11, %ymm11, %ymm22
	vmovapd	%ymm13, %ymm27
	vfmadd213pd	%ymm22, %ymm13, %ymm27
	vaddpd	%ymm26, %ymm27, %ymm27
	vsqrtpd	%ymm19, %ymm9
	vsqrtpd	%ymm27, %ymm27
	vfmadd213pd	%ymm20, %ymm10, %ymm3
	vfmadd213pd	%ymm2, %ymm10, %ymm13
	vmulpd	%ymm13, %ymm9, %ymm31
	vfmsub231pd	%ymm3, %ymm27, %ymm31
	vmovupd	1392(%rsp), %ymm0
	vsubpd	%ymm6, %ymm0, %ymm11
	vsubpd	%ymm1, %ymm0, %ymm12
	vmovupd	1840(%rsp), %ymm18
	vmulpd	%ymm18, %ymm12, %ymm20
	vmovapd	%ymm17, %ymm6
	vfmsub231pd	%ymm11, %ymm17, %ymm20
	vmulpd	%ymm11, %ymm30, %ymm2
	vmovupd	160(%rsp), %ymm3
	vfmsub231pd	%ymm3, %ymm12, %ymm2
	vmovupd	%ymm2, 384(%rsp)
	vmulpd	%ymm3, %ymm3, %ymm5
	vfmadd231pd	%ymm18, %ymm18, %ymm5
	vmovapd	%ymm11, %ymm13
	vfmadd213pd	%ymm5, %ymm11, %ymm13
	vaddpd	%ymm26, %ymm13, %ymm17
	vmulpd	%ymm30, %ymm30, %ymm13
	vmovapd	%ymm30, %ymm3
	vmovupd	%ymm30, 1776(%rsp)
	vfmadd231pd	%ymm6, %ymm6, %ymm13
	vmovupd	%ymm6, 1648(%rsp)
	vsqrtpd	%ymm17, %ymm17
	vmovapd	%ymm12, %ymm30
	vfmadd213pd	%ymm13, %ymm12, %ymm30
	vaddpd	%ymm26, %ymm30, %ymm30
	vsqrtpd	%ymm30, %ymm30
	vfmadd213pd	736(%rsp), %ymm10, %ymm11
	vfmadd213pd	704(%rsp), %ymm10, %ymm12
	vmulpd	%ymm12, %ymm17, %ymm12
	vfmsub231pd	%ymm11, %ymm30, %ymm12
	vmulpd	%ymm21, %ymm15, %ymm11
	vmulpd	%ymm24, %ymm23, %ymm21
	vmulpd	%ymm27, %ymm9, %ymm9
	vmulpd	%ymm30, %ymm17, %ymm0
	vmovupd	%ymm0, 912(%rsp)
	vmovupd	576(%rsp), %ymm0
	vmulpd	640(%rsp), %ymm0, %ymm23
	vmovupd	512(%rsp), %ymm0
	vfmsub231pd	672(%rsp), %ymm0, %ymm23
	vmovupd	%ymm23, 2288(%rsp)
	vmulpd	%ymm25, %ymm26, %ymm27
	vfmadd213pd	%ymm27, %ymm23, %ymm23
	vmovupd	256(%rsp), %ymm2
	vmovapd	%ymm2, %ymm30
	vfmadd213pd	%ymm23, %ymm2, %ymm30
	vbroadcastsd	.LCPI2_1(%rip), %ymm19
	vmovupd	192(%rsp), %ymm0
	vfmadd231pd	%ymm0, %ymm0, %ymm30
	vfmadd213pd	%ymm19, %ymm11, %ymm30
	vmulpd	480(%rsp), %ymm4, %ymm24
	vfmsub231pd	448(%rsp), %ymm29, %ymm24
	vmovupd	%ymm24, 2192(%rsp)
	vfmadd213pd	%ymm27, %ymm24, %ymm24
	vmovupd	224(%rsp), %ymm1
	vmovapd	%ymm1, %ymm11
	vfmadd213pd	%ymm24, %ymm1, %ymm11
	vmovupd	288(%rsp), %ymm4
	vfmadd231pd	%ymm4, %ymm4, %ymm11
	vfmadd213pd	%ymm19, %ymm21, %ymm11
	vmovupd	(%r15,%r8,8), %ymm25
	vmulpd	%ymm25, %ymm14, %ymm14
	vdivpd	%ymm30, %ymm14, %ymm30
	vmovupd	%ymm30, 1904(%rsp)
	vmulpd	%ymm25, %ymm16, %ymm14
	vdivpd	%ymm11, %ymm14, %ymm29
	vmovupd	1104(%rsp), %ymm11
	vmulpd	544(%rsp), %ymm11, %ymm21
	vmovupd	1712(%rsp), %ymm17
	vfmsub231pd	608(%rsp), %ymm17, %ymm21
	vmovupd	%ymm21, 2160(%rsp)
	vfmadd213pd	%ymm27, %ymm21, %ymm21
	vmovupd	320(%rsp), %ymm16
	vmovapd	%ymm16, %ymm11
	vfmadd213pd	%ymm21, %ymm16, %ymm11
	vmovupd	352(%rsp), %ymm14
	vfmadd231pd	%ymm14, %ymm14, %ymm11
	vfmadd213pd	%ymm19, %ymm9, %ymm11
	vmulpd	%ymm25, %ymm31, %ymm9
	vdivpd	%ymm11, %ymm9, %ymm15
	vmulpd	160(%rsp), %ymm6, %ymm9
	vfmsub231pd	%ymm18, %ymm3, %ymm9
	vmovupd	%ymm9, 2128(%rsp)
	vfmadd231pd	%ymm9, %ymm9, %ymm27
	vmovupd	384(%rsp), %ymm6
	vmovapd	%ymm6, %ymm9
	vfmadd213pd	%ymm27, %ymm6, %ymm9
	vfmadd231pd	%ymm20, %ymm20, %ymm9
	vfmadd132pd	912(%rsp), %ymm19, %ymm9
	vmulpd	%ymm25, %ymm12, %ymm11
	vdivpd	%ymm9, %ymm11, %ymm9
	vfmadd213pd	-80(%rsp), %ymm30, %ymm0
	vmovupd	%ymm0, 192(%rsp)
	vmovupd	%ymm29, 1936(%rsp)
	vfmadd213pd	-48(%rsp), %ymm29, %ymm4
	vmovupd	%ymm4, 288(%rsp)
	vmovupd	%ymm15, 2000(%rsp)
	vfmadd213pd	976(%rsp), %ymm15, %ymm14
	vmovupd	%ymm14, 352(%rsp)
	vmovupd	%ymm9, 2032(%rsp)
	vfmadd213pd	-112(%rsp), %ymm9, %ymm20
	vmovupd	%ymm20, 912(%rsp)
	vfmadd213pd	1072(%rsp), %ymm30, %ymm2
	vmovupd	%ymm2, 256(%rsp)
	vfmadd213pd	1008(%rsp), %ymm29, %ymm1
	vmovupd	%ymm1, 224(%rsp)
	vfmadd213pd	1040(%rsp), %ymm15, %ymm16
	vmovupd	%ymm16, 320(%rsp)
	vfmadd213pd	944(%rsp), %ymm9, %ymm6
	vmovupd	%ymm6, 384(%rsp)
	vmovupd	1232(%rsp), %ymm0
	vmovupd	1808(%rsp), %ymm1
	vsubpd	%ymm1, %ymm0, %ymm9
	vmulpd	512(%rsp), %ymm9, %ymm2
	vmovupd	1744(%rsp), %ymm4
	vsubpd	%ymm4, %ymm0, %ymm11
	vfmsub231pd	576(%rsp), %ymm11, %ymm2
	vmovupd	%ymm2, -80(%rsp)
	vmovupd	1200(%rsp), %ymm0
	vsubpd	%ymm1, %ymm0, %ymm12
	vmulpd	448(%rsp), %ymm12, %ymm2
	vsubpd	%ymm4, %ymm0, %ymm14
	vfmsub231pd	1680(%rsp), %ymm14, %ymm2
	vmovupd	%ymm2, -48(%rsp)
	vmovupd	1168(%rsp), %ymm0
	vsubpd	%ymm1, %ymm0, %ymm16
	vmovapd	%ymm1, %ymm31
	vmulpd	%ymm17, %ymm16, %ymm29
	vsubpd	%ymm4, %ymm0, %ymm17
	vfmsub231pd	1104(%rsp), %ymm17, %ymm29
	vmovupd	1136(%rsp), %ymm0
	vsubpd	%ymm4, %ymm0, %ymm30
	vsubpd	%ymm1, %ymm0, %ymm31
	vmulpd	%ymm18, %ymm31, %ymm0
	vfmsub231pd	1648(%rsp), %ymm30, %ymm0
	vmovupd	%ymm0, -112(%rsp)
	vmulpd	672(%rsp), %ymm11, %ymm20
	vfmsub231pd	640(%rsp), %ymm9, %ymm20
	vmovupd	2224(%rsp), %ymm4
	vfmadd231pd	%ymm11, %ymm11, %ymm4
	vmovupd	2320(%rsp), %ymm1
	vfmadd231pd	%ymm11, %ymm10, %ymm1
	vmulpd	1872(%rsp), %ymm14, %ymm15
	vfmsub231pd	480(%rsp), %ymm12, %ymm15
	vfmadd231pd	%ymm14, %ymm14, %ymm7
	vmovupd	2096(%rsp), %ymm2
	vfmadd231pd	%ymm14, %ymm10, %ymm2
	vmulpd	608(%rsp), %ymm17, %ymm18
	vfmadd231pd	%ymm17, %ymm17, %ymm8
	vmovupd	1968(%rsp), %ymm3
	vfmadd231pd	%ymm17, %ymm10, %ymm3
	vfmsub231pd	544(%rsp), %ymm16, %ymm18
	vmulpd	1776(%rsp), %ymm30, %ymm6
	vfmadd231pd	%ymm30, %ymm30, %ymm5
	vmovupd	736(%rsp), %ymm17
	vfmadd231pd	%ymm30, %ymm10, %ymm17
	vmovupd	2384(%rsp), %ymm0
	vfmadd231pd	%ymm9, %ymm9, %ymm0
	vmovupd	2352(%rsp), %ymm14
	vfmadd231pd	%ymm9, %ymm10, %ymm14
	vfmsub231pd	160(%rsp), %ymm31, %ymm6
	vfmadd231pd	%ymm12, %ymm12, %ymm28
	vmovupd	2256(%rsp), %ymm11
	vfmadd231pd	%ymm12, %ymm10, %ymm11
	vfmadd231pd	%ymm16, %ymm16, %ymm22
	vmovupd	2064(%rsp), %ymm9
	vfmadd231pd	%ymm16, %ymm10, %ymm9
	vmovupd	704(%rsp), %ymm30
	vfmadd231pd	%ymm31, %ymm10, %ymm30
	vfmadd231pd	%ymm31, %ymm31, %ymm13
	vaddpd	%ymm26, %ymm4, %ymm16
	vaddpd	%ymm26, %ymm7, %ymm10
	vaddpd	%ymm26, %ymm8, %ymm8
	vaddpd	%ymm26, %ymm5, %ymm4
	vaddpd	%ymm26, %ymm0, %ymm7
	vaddpd	%ymm26, %ymm28, %ymm12
	vaddpd	%ymm26, %ymm22, %ymm5
	vaddpd	%ymm26, %ymm13, %ymm13
	vsqrtpd	%ymm16, %ymm26
	vsqrtpd	%ymm7, %ymm28
	vmulpd	%ymm14, %ymm26, %ymm7
	vfmsub231pd	%ymm1, %ymm28, %ymm7
	vsqrtpd	%ymm10, %ymm10
	vsqrtpd	%ymm12, %ymm12
	vmulpd	%ymm11, %ymm10, %ymm14
	vfmsub231pd	%ymm2, %ymm12, %ymm14
	vsqrtpd	%ymm8, %ymm8
	vsqrtpd	%ymm5, %ymm5
	vmulpd	%ymm9, %ymm8, %ymm16
	vfmsub231pd	%ymm3, %ymm5, %ymm16
	vsqrtpd	%ymm4, %ymm3
	vsqrtpd	%ymm13, %ymm13
	vmulpd	%ymm30, %ymm3, %ymm2
	vfmsub231pd	%ymm17, %ymm13, %ymm2
	vmulpd	%ymm28, %ymm26, %ymm9
	vmulpd	%ymm12, %ymm10, %ymm10
	vmulpd	%ymm5, %ymm8, %ymm5
	vmovupd	2480(%rsp), %ymm8
	vmulpd	%ymm3, %ymm13, %ymm3
	vfmadd231pd	%ymm20, %ymm20, %ymm23
	vmovupd	-80(%rsp), %ymm4
	vfmadd231pd	%ymm4, %ymm4, %ymm23
	vfmadd213pd	%ymm19, %ymm9, %ymm23
	vmovupd	2448(%rsp), %ymm9
	vfmadd231pd	%ymm15, %ymm15, %ymm24
	vmovupd	-48(%rsp), %ymm1
	vfmadd231pd	%ymm1, %ymm1, %ymm24
	vfmadd213pd	%ymm19, %ymm10, %ymm24
	vmovupd	2416(%rsp), %ymm10
	vfmadd231pd	%ymm18, %ymm18, %ymm21
	vfmadd231pd	%ymm29, %ymm29, %ymm21
	vfmadd213pd	%ymm19, %ymm5, %ymm21
	vfmadd231pd	%ymm6, %ymm6, %ymm27
	vmovupd	-112(%rsp), %ymm11
	vfmadd231pd	%ymm11, %ymm11, %ymm27
	vfmadd213pd	%ymm19, %ymm3, %ymm27
	vmulpd	%ymm25, %ymm7, %ymm3
	vdivpd	%ymm23, %ymm3, %ymm3
	vmovupd	1904(%rsp), %ymm0
	vsubpd	%ymm3, %ymm0, %ymm5
	vfmadd231pd	2288(%rsp), %ymm5, %ymm10
	vmulpd	%ymm25, %ymm14, %ymm5
	vdivpd	%ymm24, %ymm5, %ymm5
	vmovupd	1936(%rsp), %ymm0
	vsubpd	%ymm5, %ymm0, %ymm7
	vfmadd231pd	2192(%rsp), %ymm7, %ymm9
	vmovapd	%ymm4, %ymm0
	vfmadd213pd	192(%rsp), %ymm3, %ymm0
	vmovupd	%ymm0, -80(%rsp)
	vfmadd213pd	256(%rsp), %ymm3, %ymm20
	vmovupd	%ymm20, 1072(%rsp)
	vmulpd	%ymm25, %ymm16, %ymm3
	vdivpd	%ymm21, %ymm3, %ymm3
	vmovupd	2000(%rsp), %ymm0
	vsubpd	%ymm3, %ymm0, %ymm7
	vfmadd231pd	2160(%rsp), %ymm7, %ymm8
	vmovapd	%ymm1, %ymm0
	vfmadd213pd	288(%rsp), %ymm5, %ymm0
	vmovupd	%ymm0, -48(%rsp)
	vfmadd213pd	224(%rsp), %ymm5, %ymm15
	vmovupd	%ymm15, 1008(%rsp)
	vmovapd	%ymm11, %ymm0
	vmulpd	%ymm25, %ymm2, %ymm2
	vdivpd	%ymm27, %ymm2, %ymm2
	vmovupd	2032(%rsp), %ymm1
	vsubpd	%ymm2, %ymm1, %ymm5
	vmovupd	416(%rsp), %ymm7
	vfmadd231pd	2128(%rsp), %ymm5, %ymm7
	vmovupd	%ymm7, 416(%rsp)
	vmovupd	416(%rsp), %ymm7
	vfmadd213pd	352(%rsp), %ymm3, %ymm29
	vmovupd	%ymm29, 976(%rsp)
	vfmadd213pd	320(%rsp), %ymm3, %ymm18
	vmovupd	%ymm18, 1040(%rsp)
	vfmadd213pd	912(%rsp), %ymm2, %ymm0
	vmovupd	%ymm0, -112(%rsp)
	vfmadd213pd	384(%rsp), %ymm2, %ymm6
	vmovupd	%ymm6, 944(%rsp)
	addq	$4, %r8
	cmpq	%r8, %rsi
	jne	.LBB2_13
	vmovupd	-80(%rsp), %ymm0
	vextractf128	$1, %ymm0, %xmm2
	vaddpd	%xmm2, %xmm0, %xmm2
	vpermilpd	$1, %xmm2, %xmm3
	vaddsd	%xmm3, %xmm2, %xmm5
	vmovupd	-48(%rsp), %ymm0
	vextractf128	$1, %ymm0, %xmm2
	vaddpd	%xmm2, %xmm0, %xmm1
	vpermilpd	$1, %xmm1, %xmm2
	vaddsd	%xmm2, %xmm1, %xmm6
	vmovupd	976(%rsp), %ymm0
	vextractf128	$1, %ymm0, %xmm1
	vaddpd	%xmm1, %xmm0, %xmm1
	vpermilpd	$1, %xmm1, %xmm2
	vaddsd	%xmm2, %xmm1, %xmm22
	vmovupd	-112(%rsp), %ymm0
	vextractf128	$1, %ymm0, %xmm1
	vaddpd	%xmm1, %xmm0, %xmm0
	vpermilpd	$1, %xmm0, %xmm1
	vaddsd	%xmm1, %xmm0, %xmm15
	vextractf128	$1, %ymm10, %xmm0
	vaddpd	%xmm0, %xmm10, %xmm0
	vpermilpd	$1, %xmm0, %xmm1
	vaddsd	%xmm1, %xmm0, %xmm26
	vextractf128	$1, %ymm9, %xmm0
	vaddpd	%xmm0, %xmm9, %xmm0
	vpermilpd	$1, %xmm0, %xmm1
	vaddsd	%xmm1, %xmm0, %xmm24
	vextractf128	$1, %ymm8, %xmm0
	vaddpd	%xmm0, %xmm8, %xmm0
	vpermilpd	$1, %xmm0, %xmm1
	vaddsd	%xmm1, %xmm0, %xmm29
	vextractf128	$1, %ymm7, %xmm0
	vaddpd	%xmm0, %xmm7, %xmm0
	vpermilpd	$1, %xmm0, %xmm1
	vaddsd	%xmm1, %xmm0, %xmm18
	vmovupd	1072(%rsp), %ymm1
	vextractf128	$1, %ymm1, %xmm0
	vaddpd	%xmm0, %xmm1, %xmm0
	vpermilpd	$1, %xmm0, %xmm1
	vaddsd	%xmm1, %xmm0, %xmm7
	vmovupd	1008(%rsp), %ymm1
	vextractf128	$1, %ymm1, %xmm0
	vaddpd	%xmm0, %xmm1, %xmm0
	vpermilpd	$1, %xmm0, %xmm1
	vaddsd	%xmm1, %xmm0, %xmm4
	vmovupd	1040(%rsp), %ymm1
	vextractf128	$1, %ymm1, %xmm0
	vaddpd	%xmm0, %xmm1, %xmm0
	vpermilpd	$1, %xmm0, %xmm1
	vaddsd	%xmm1, %xmm0, %xmm19
	vmovupd	944(%rsp), %ymm17
	vextractf32x4	$1, %ymm17, %xmm0
	vaddpd	%xmm0, %xmm17, %xmm0
	vpermilpd	$1, %xmm0, %xmm1
	vaddsd	%xmm1, %xmm0, %xmm0
	cmpq	%r12, %rsi
	vmovapd	144(%rsp), %xmm3
	vmovapd	128(%rsp), %xmm21
	vmovapd	112(%rsp), %xmm17
	vmovapd	96(%rsp), %xmm12
	vmovapd	80(%rsp), %xmm13
	vmovapd	64(%rsp), %xmm14
	vmovapd	48(%rsp), %xmm31
	vmovapd	32(%rsp), %xmm16
	movq	%r14, %rax
	vmovapd	880(%rsp), %xmm1
	vmovapd	864(%rsp), %xmm20
	vmovapd	848(%rsp), %xmm27
	vmovapd	832(%rsp), %xmm25
	vmovapd	816(%rsp), %xmm8
	vmovapd	800(%rsp), %xmm9
	vmovapd	784(%rsp), %xmm10
	vmovapd	768(%rsp), %xmm11
	je	.LBB2_17
	jmp	.LBB2_15
.LBB2_7:
	xorl	%esi, %esi
	vxorpd	%xmm19, %xmm19, %xmm19
	vxorpd	%xmm4, %xmm4, %xmm4
	vxorpd	%xmm7, %xmm7, %xmm7
	vxorpd	%xmm18, %xmm18, %xmm18
	vxorpd	%xmm29, %xmm29, %xmm29
	vxorpd	%xmm24, %xmm24, %xmm24
	vxorpd	%xmm26, %xmm26, %xmm26
	vxorpd	%xmm15, %xmm15, %xmm15
	vxorpd	%xmm22, %xmm22, %xmm22
	vxorpd	%xmm6, %xmm6, %xmm6
	vxorpd	%xmm5, %xmm5, %xmm5
	movq	%r14, %rax
.LBB2_15:
	vunpcklpd	%xmm8, %xmm1, %xmm1
	vmovapd	%xmm1, 576(%rsp)
	vunpcklpd	%xmm9, %xmm20, %xmm1
	vmovapd	%xmm1, 544(%rsp)
	vunpcklpd	%xmm10, %xmm27, %xmm1
	vmovapd	%xmm1, 512(%rsp)
	vunpcklpd	%xmm11, %xmm25, %xmm1
	vmovapd	%xmm1, 480(%rsp)
	addl	%esi, %eax
	addl	%esi, %r10d
	addl	%esi, %ebx
	addl	%esi, %ecx
	leaq	(%r9,%rsi,8), %rdx
	movq	%rdx, 448(%rsp)
	leaq	(%r15,%rsi,8), %r9
	leaq	(%r11,%rsi,8), %r14
	leaq	(,%rsi,8), %rdx
	addq	%r13, %rdx
	subq	%rsi, %r12
	xorl	%esi, %esi
	.p2align	4, 0x90
.LBB2_16:
	vmovsd	%xmm6, 160(%rsp)
	vmovsd	%xmm19, 192(%rsp)
	vmovsd	%xmm22, 224(%rsp)
	vmovsd	%xmm15, 256(%rsp)
	vmovsd	%xmm7, 288(%rsp)
	vmovsd	%xmm5, 320(%rsp)
	vmovsd	%xmm4, 352(%rsp)
	vmovsd	%xmm0, 384(%rsp)
	vmovsd	%xmm26, 416(%rsp)
	vmovsd	%xmm24, -112(%rsp)
	vmovsd	%xmm29, -80(%rsp)
	vmovsd	%xmm18, -48(%rsp)
	vmovsd	(%rdx,%rsi,8), %xmm8
	leal	(%rcx,%rsi), %edi
	leal	(%rbx,%rsi), %ebp
	movslq	%ebp, %rbp
	movslq	%edi, %rdi
	vmovsd	(%r13,%rbp,8), %xmm7
	vmovsd	(%r14,%rsi,8), %xmm4
	leal	(%r10,%rsi), %ebp
	movslq	%ebp, %rbp
	movq	%r12, %r15
	leal	(%rax,%rsi), %r12d
	movq	%r10, %r8
	movq	%rax, %r10
	movslq	%r12d, %rax
	movq	%r15, %r12
	vmovsd	(%r11,%rax,8), %xmm1
	movq	%r10, %rax
	movq	%r8, %r10
	vsubsd	%xmm8, %xmm3, %xmm10
	vsubsd	%xmm8, %xmm21, %xmm28
	vsubsd	%xmm8, %xmm17, %xmm5
	vsubsd	%xmm8, %xmm12, %xmm0
	vmovapd	%xmm0, 672(%rsp)
	vsubsd	%xmm7, %xmm13, %xmm27
	vsubsd	%xmm7, %xmm14, %xmm9
	vsubsd	%xmm7, %xmm31, %xmm20
	vsubsd	%xmm7, %xmm16, %xmm2
	vmovapd	%xmm2, 640(%rsp)
	vsubsd	%xmm4, %xmm3, %xmm26
	vsubsd	%xmm4, %xmm21, %xmm11
	vsubsd	%xmm4, %xmm17, %xmm21
	vsubsd	%xmm4, %xmm12, %xmm6
	vmovapd	%xmm6, 608(%rsp)
	vsubsd	%xmm1, %xmm13, %xmm30
	vsubsd	%xmm1, %xmm14, %xmm13
	vsubsd	%xmm1, %xmm31, %xmm3
	vmovddup	(%r13,%rdi,8), %xmm15
	vmovddup	(%r11,%rbp,8), %xmm22
	vsubsd	%xmm1, %xmm16, %xmm24
	vsubsd	%xmm8, %xmm4, %xmm4
	vsubsd	%xmm15, %xmm22, %xmm25
	vsubsd	%xmm7, %xmm1, %xmm1
	vmulsd	%xmm4, %xmm4, %xmm12
	vmulsd	%xmm10, %xmm4, %xmm18
	vfmadd231sd	%xmm25, %xmm25, %xmm12
	vmulsd	%xmm28, %xmm4, %xmm14
	vfmadd231sd	%xmm27, %xmm1, %xmm18
	vfmadd231sd	%xmm9, %xmm1, %xmm14
	vmulsd	%xmm5, %xmm4, %xmm17
	vfmadd231sd	%xmm20, %xmm1, %xmm17
	vmulsd	%xmm0, %xmm4, %xmm7
	vfmadd231sd	%xmm2, %xmm1, %xmm7
	vmovapd	%xmm7, 736(%rsp)
	vmulsd	%xmm26, %xmm4, %xmm19
	vmulsd	%xmm11, %xmm4, %xmm16
	vmulsd	%xmm21, %xmm4, %xmm8
	vmulsd	%xmm6, %xmm4, %xmm0
	vfmadd231sd	%xmm1, %xmm1, %xmm12
	vfmadd231sd	%xmm30, %xmm1, %xmm19
	vfmadd231sd	%xmm13, %xmm1, %xmm16
	vfmadd231sd	%xmm3, %xmm1, %xmm8
	vfmadd231sd	%xmm1, %xmm24, %xmm0
	vmovapd	%xmm0, 704(%rsp)
	vmulsd	%xmm10, %xmm30, %xmm31
	vfmsub231sd	%xmm27, %xmm26, %xmm31
	vmulsd	%xmm10, %xmm10, %xmm2
	vfmadd231sd	%xmm27, %xmm27, %xmm2
	vmulsd	%xmm26, %xmm26, %xmm4
	vfmadd231sd	%xmm30, %xmm30, %xmm4
	vmovddup	%xmm30, %xmm30
	vmovddup	%xmm27, %xmm7
	vmovapd	576(%rsp), %xmm0
	vsubpd	%xmm22, %xmm0, %xmm1
	vmulpd	%xmm7, %xmm1, %xmm23
	vsubpd	%xmm15, %xmm0, %xmm0
	vfmsub231pd	%xmm30, %xmm0, %xmm23
	vmovddup	%xmm10, %xmm10
	vmovddup	%xmm26, %xmm7
	vmulpd	%xmm0, %xmm7, %xmm30
	vfmsub231pd	%xmm10, %xmm1, %xmm30
	vmovddup	%xmm2, %xmm2
	vmovddup	%xmm25, %xmm27
	vmovddup	%xmm18, %xmm7
	vfmadd231pd	%xmm0, %xmm0, %xmm2
	vfmadd231pd	%xmm0, %xmm27, %xmm7
	vmovddup	%xmm4, %xmm0
	vfmadd231pd	%xmm1, %xmm1, %xmm0
	vmovddup	%xmm19, %xmm4
	movq	448(%rsp), %rdi
	vmovddup	(%rdi,%rsi,8), %xmm26
	vfmadd231pd	%xmm1, %xmm27, %xmm4
	vaddpd	%xmm26, %xmm2, %xmm1
	vsqrtpd	%xmm1, %xmm25
	vaddpd	%xmm26, %xmm0, %xmm0
	vsqrtpd	%xmm0, %xmm0
	vmulpd	%xmm4, %xmm25, %xmm10
	vfmsub231pd	%xmm7, %xmm0, %xmm10
	vmulsd	%xmm28, %xmm13, %xmm18
	vfmsub231sd	%xmm9, %xmm11, %xmm18
	vmulsd	%xmm28, %xmm28, %xmm2
	vfmadd231sd	%xmm9, %xmm9, %xmm2
	vmulsd	%xmm11, %xmm11, %xmm7
	vfmadd231sd	%xmm13, %xmm13, %xmm7
	vmovddup	%xmm13, %xmm4
	vmovddup	%xmm9, %xmm1
	vmovapd	544(%rsp), %xmm6
	vsubpd	%xmm22, %xmm6, %xmm19
	vmulpd	%xmm1, %xmm19, %xmm9
	vsubpd	%xmm15, %xmm6, %xmm1
	vfmsub231pd	%xmm4, %xmm1, %xmm9
	vmovddup	%xmm28, %xmm4
	vmovddup	%xmm11, %xmm6
	vmulpd	%xmm1, %xmm6, %xmm28
	vfmsub231pd	%xmm4, %xmm19, %xmm28
	vmulpd	%xmm0, %xmm25, %xmm0
	vmovddup	%xmm2, %xmm2
	vfmadd231pd	%xmm1, %xmm1, %xmm2
	vmovddup	%xmm14, %xmm4
	vfmadd231pd	%xmm1, %xmm27, %xmm4
	vmulsd	%xmm12, %xmm26, %xmm25
	vmovapd	%xmm31, %xmm1
	vfmadd213sd	%xmm25, %xmm31, %xmm1
	vmovddup	%xmm1, %xmm13
	vfmadd231pd	%xmm30, %xmm30, %xmm13
	vfmadd231pd	%xmm23, %xmm23, %xmm13
	vmovddup	.LCPI2_1(%rip), %xmm14
	vfmadd213pd	%xmm14, %xmm0, %xmm13
	vmovddup	%xmm7, %xmm0
	vfmadd231pd	%xmm19, %xmm19, %xmm0
	vmovddup	%xmm16, %xmm1
	vfmadd231pd	%xmm19, %xmm27, %xmm1
	vaddpd	%xmm26, %xmm2, %xmm2
	vsqrtpd	%xmm2, %xmm2
	vaddpd	%xmm26, %xmm0, %xmm0
	vsqrtpd	%xmm0, %xmm0
	vmulpd	%xmm1, %xmm2, %xmm12
	vfmsub231pd	%xmm4, %xmm0, %xmm12
	vmulpd	%xmm0, %xmm2, %xmm0
	vmulsd	%xmm5, %xmm5, %xmm1
	vfmadd231sd	%xmm20, %xmm20, %xmm1
	vmulsd	%xmm21, %xmm21, %xmm2
	vfmadd231sd	%xmm3, %xmm3, %xmm2
	vmulsd	%xmm5, %xmm3, %xmm11
	vmovddup	%xmm3, %xmm3
	vfmsub231sd	%xmm20, %xmm21, %xmm11
	vmovddup	%xmm20, %xmm4
	vmovapd	512(%rsp), %xmm6
	vsubpd	%xmm22, %xmm6, %xmm7
	vmulpd	%xmm4, %xmm7, %xmm19
	vsubpd	%xmm15, %xmm6, %xmm4
	vfmsub231pd	%xmm3, %xmm4, %xmm19
	vmovddup	%xmm5, %xmm3
	vmovddup	%xmm21, %xmm5
	vmovsd	-80(%rsp), %xmm29
	vmulpd	%xmm4, %xmm5, %xmm16
	vfmsub231pd	%xmm3, %xmm7, %xmm16
	vmovddup	%xmm1, %xmm3
	vmovddup	%xmm17, %xmm5
	vfmadd231pd	%xmm4, %xmm4, %xmm3
	vfmadd231pd	%xmm4, %xmm27, %xmm5
	vmovapd	%xmm18, %xmm1
	vfmadd213sd	%xmm25, %xmm18, %xmm1
	vmovddup	%xmm1, %xmm1
	vfmadd231pd	%xmm28, %xmm28, %xmm1
	vfmadd231pd	%xmm9, %xmm9, %xmm1
	vfmadd213pd	%xmm14, %xmm0, %xmm1
	vmovddup	%xmm2, %xmm0
	vfmadd231pd	%xmm7, %xmm7, %xmm0
	vmovddup	%xmm8, %xmm2
	vfmadd231pd	%xmm7, %xmm27, %xmm2
	vaddpd	%xmm26, %xmm3, %xmm3
	vsqrtpd	%xmm3, %xmm4
	vaddpd	%xmm26, %xmm0, %xmm0
	vsqrtpd	%xmm0, %xmm0
	vmulpd	%xmm2, %xmm4, %xmm17
	vfmsub231pd	%xmm5, %xmm0, %xmm17
	vmulpd	%xmm0, %xmm4, %xmm8
	vmovapd	672(%rsp), %xmm3
	vmulsd	%xmm3, %xmm3, %xmm7
	vmovapd	640(%rsp), %xmm21
	vfmadd231sd	%xmm21, %xmm21, %xmm7
	vmovapd	608(%rsp), %xmm5
	vmulsd	%xmm5, %xmm5, %xmm4
	vfmadd231sd	%xmm24, %xmm24, %xmm4
	vmovapd	480(%rsp), %xmm2
	vsubpd	%xmm15, %xmm2, %xmm6
	vmulsd	%xmm3, %xmm24, %xmm0
	vmovapd	%xmm3, %xmm20
	vfmsub231sd	%xmm21, %xmm5, %xmm0
	vmovapd	%xmm21, %xmm15
	vmovapd	%xmm5, %xmm21
	vsubpd	%xmm22, %xmm2, %xmm3
	vmovddup	%xmm24, %xmm5
	vmovsd	-112(%rsp), %xmm24
	vmovddup	%xmm15, %xmm2
	vmulpd	%xmm2, %xmm3, %xmm15
	vfmsub231pd	%xmm5, %xmm6, %xmm15
	vmovddup	%xmm20, %xmm2
	vmovddup	%xmm21, %xmm5
	vmulpd	%xmm6, %xmm5, %xmm20
	vfmsub231pd	%xmm2, %xmm3, %xmm20
	vmovddup	%xmm7, %xmm2
	vfmadd231pd	%xmm6, %xmm6, %xmm2
	vmovddup	736(%rsp), %xmm7
	vfmadd231pd	%xmm6, %xmm27, %xmm7
	vmovddup	704(%rsp), %xmm6
	vfmadd231pd	%xmm3, %xmm27, %xmm6
	vmovddup	%xmm4, %xmm4
	vfmadd231pd	%xmm3, %xmm3, %xmm4
	vaddpd	%xmm26, %xmm2, %xmm2
	vaddpd	%xmm26, %xmm4, %xmm3
	vmovsd	416(%rsp), %xmm26
	vmovapd	%xmm11, %xmm4
	vfmadd213sd	%xmm25, %xmm11, %xmm4
	vmovddup	%xmm4, %xmm4
	vfmadd231pd	%xmm16, %xmm16, %xmm4
	vfmadd231pd	%xmm19, %xmm19, %xmm4
	vfmadd213pd	%xmm14, %xmm8, %xmm4
	vsqrtpd	%xmm2, %xmm2
	vsqrtpd	%xmm3, %xmm3
	vmulpd	%xmm6, %xmm2, %xmm6
	vfmsub231pd	%xmm7, %xmm3, %xmm6
	vmulpd	%xmm3, %xmm2, %xmm2
	vfmadd231sd	%xmm0, %xmm0, %xmm25
	vmovddup	%xmm25, %xmm3
	vfmadd231pd	%xmm20, %xmm20, %xmm3
	vfmadd231pd	%xmm15, %xmm15, %xmm3
	vfmadd213pd	%xmm14, %xmm2, %xmm3
	vmovapd	64(%rsp), %xmm14
	vmovddup	(%r9,%rsi,8), %xmm2
	vmulpd	%xmm2, %xmm10, %xmm7
	vdivpd	%xmm13, %xmm7, %xmm7
	vmovapd	80(%rsp), %xmm13
	vpermilpd	$1, %xmm7, %xmm5
	vsubsd	%xmm5, %xmm7, %xmm5
	vfmadd231sd	%xmm5, %xmm31, %xmm26
	vmulpd	%xmm2, %xmm12, %xmm5
	vmovapd	96(%rsp), %xmm12
	vdivpd	%xmm1, %xmm5, %xmm1
	vpermilpd	$1, %xmm1, %xmm5
	vsubsd	%xmm5, %xmm1, %xmm5
	vfmadd231sd	%xmm5, %xmm18, %xmm24
	vmovsd	-48(%rsp), %xmm18
	vmulpd	%xmm2, %xmm17, %xmm5
	vdivpd	%xmm4, %xmm5, %xmm4
	vpermilpd	$1, %xmm4, %xmm5
	vsubsd	%xmm5, %xmm4, %xmm5
	vfmadd231sd	%xmm5, %xmm11, %xmm29
	vmulpd	%xmm2, %xmm6, %xmm2
	vmovapd	112(%rsp), %xmm17
	vdivpd	%xmm3, %xmm2, %xmm2
	vpermilpd	$1, %xmm2, %xmm3
	vsubsd	%xmm3, %xmm2, %xmm3
	vfmadd231sd	%xmm3, %xmm0, %xmm18
	vmulpd	%xmm23, %xmm7, %xmm0
	vaddsd	320(%rsp), %xmm0, %xmm3
	vpermilpd	$1, %xmm0, %xmm0
	vaddsd	%xmm0, %xmm3, %xmm5
	vmulpd	%xmm1, %xmm9, %xmm0
	vaddsd	160(%rsp), %xmm0, %xmm3
	vpermilpd	$1, %xmm0, %xmm0
	vaddsd	%xmm0, %xmm3, %xmm6
	vmulpd	%xmm19, %xmm4, %xmm0
	vaddsd	224(%rsp), %xmm0, %xmm3
	vpermilpd	$1, %xmm0, %xmm0
	vaddsd	%xmm0, %xmm3, %xmm22
	vmulpd	%xmm2, %xmm15, %xmm0
	vmovapd	48(%rsp), %xmm31
	vaddsd	256(%rsp), %xmm0, %xmm3
	vpermilpd	$1, %xmm0, %xmm0
	vaddsd	%xmm0, %xmm3, %xmm15
	vmulpd	%xmm30, %xmm7, %xmm0
	vmulpd	%xmm28, %xmm1, %xmm1
	vmulpd	%xmm16, %xmm4, %xmm3
	vmovapd	32(%rsp), %xmm16
	vmulpd	%xmm20, %xmm2, %xmm2
	vaddsd	288(%rsp), %xmm0, %xmm4
	vpermilpd	$1, %xmm0, %xmm0
	vaddsd	%xmm0, %xmm4, %xmm7
	vaddsd	352(%rsp), %xmm1, %xmm0
	vpermilpd	$1, %xmm1, %xmm1
	vaddsd	%xmm1, %xmm0, %xmm4
	vaddsd	192(%rsp), %xmm3, %xmm0
	vpermilpd	$1, %xmm3, %xmm1
	vmovapd	128(%rsp), %xmm21
	vaddsd	%xmm1, %xmm0, %xmm19
	vaddsd	384(%rsp), %xmm2, %xmm0
	vpermilpd	$1, %xmm2, %xmm1
	vmovapd	144(%rsp), %xmm3
	vaddsd	%xmm1, %xmm0, %xmm0
	incq	%rsi
	cmpq	%rsi, %r15
	jne	.LBB2_16
	jmp	.LBB2_17
.LBB2_18:
	addq	$2520, %rsp
	popq	%rbx
	popq	%r12
	popq	%r13
	popq	%r14
	popq	%r15
	popq	%rbp
	vzeroupper
	retq
.Lfunc_end2:
	.size	function_body, .Lfunc_end2-function_body

	.p2align	4, 0x90
	.type	cpu_parallel_range_for_task,@function
cpu_parallel_range_for_task:
	.cfi_startproc
	pushq	%rbp
	.cfi_def_cfa_offset 16
	.cfi_offset %rbp, -16
	movq	%rsp, %rbp
	.cfi_def_cfa_register %rbp
	pushq	%r15
	pushq	%r14
	pushq	%r13
	pushq	%r12
	pushq	%rbx
	subq	$72, %rsp
	.cfi_offset %rbx, -56
	.cfi_offset %r12, -48
	.cfi_offset %r13, -40
	.cfi_offset %r14, -32
	.cfi_offset %r15, -24
	movl	%edx, %r12d
	movl	%esi, %eax
	movq	(%rdi), %rdx
	movq	8(%rdi), %r8
	movq	16(%rdi), %r14
	movq	24(%rdi), %rcx
	movq	%rcx, -72(%rbp)
	movq	32(%rdi), %rcx
	movl	40(%rdi), %esi
	movl	44(%rdi), %ebx
	movl	48(%rdi), %r13d
	movl	52(%rdi), %edi
	movq	%rsp, %r15
	addq	$15, %rcx
	andq	$-16, %rcx
	subq	%rcx, %r15
	movq	%r15, %rsp
	testq	%r8, %r8
	movq	%rdx, -64(%rbp)
	je	.LBB3_2
	movl	%edi, -44(%rbp)
	movq	%rdx, %rdi
	movl	%esi, -52(%rbp)
	movq	%r15, %rsi
	movl	%eax, -48(%rbp)
	callq	*%r8
	movl	-44(%rbp), %edi
	movl	-48(%rbp), %eax
	movl	-52(%rbp), %esi
	movq	-64(%rbp), %rdx
.LBB3_2:
	movups	(%rdx), %xmm0
	movups	16(%rdx), %xmm1
	movaps	%xmm1, -96(%rbp)
	movaps	%xmm0, -112(%rbp)
	movl	%eax, -96(%rbp)
	cmpl	$-1, %edi
	je	.LBB3_7
	cmpl	$1, %edi
	jne	.LBB3_10
	imull	%r13d, %r12d
	addl	%esi, %r12d
	addl	%r12d, %r13d
	cmpl	%r13d, %ebx
	cmovll	%ebx, %r13d
	cmpl	%r13d, %r12d
	jge	.LBB3_10
	leaq	-112(%rbp), %rbx
	.p2align	4, 0x90
.LBB3_6:
	movq	%rbx, %rdi
	movq	%r15, %rsi
	movl	%r12d, %edx
	callq	*%r14
	incl	%r12d
	cmpl	%r13d, %r12d
	jl	.LBB3_6
	jmp	.LBB3_10
.LBB3_7:
	imull	%r13d, %r12d
	subl	%r12d, %ebx
	imull	%ebx, %r13d
	cmpl	%r13d, %esi
	cmovgl	%esi, %r13d
	cmpl	%r13d, %ebx
	jle	.LBB3_10
	leaq	-112(%rbp), %r12
	.p2align	4, 0x90
.LBB3_9:
	decl	%ebx
	movq	%r12, %rdi
	movq	%r15, %rsi
	movl	%ebx, %edx
	callq	*%r14
	cmpl	%r13d, %ebx
	jg	.LBB3_9
.LBB3_10:
	movq	-72(%rbp), %rax
	testq	%rax, %rax
	je	.LBB3_12
	movq	-64(%rbp), %rdi
	movq	%r15, %rsi
	callq	*%rax
.LBB3_12:
	leaq	-40(%rbp), %rsp
	popq	%rbx
	popq	%r12
	popq	%r13
	popq	%r14
	popq	%r15
	popq	%rbp
	.cfi_def_cfa %rsp, 8
	retq
.Lfunc_end3:
	.size	cpu_parallel_range_for_task, .Lfunc_end3-cpu_parallel_range_for_task
	.cfi_endproc

	.ident	"Ubuntu clang version 14.0.6"
	.section	".note.GNU-stack","",@progbits
